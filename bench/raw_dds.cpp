// swarm-bench-raw: the raw Cyclone DDS baseline of `swarm bench`, written against the C API only
// (no swarm_dds wrapper, no partitions, no swarm process logic), with the same generated types
// (swarm::msg::Pose and Reading) that swarm's topics carry, so that every swarm figure can be
// printed beside the figure of the same pattern in plain DDS, measured in the same run.
//
//   swarm-bench-raw pong --domain D [--delay-ms L]  answers every Pose on bench/ping with a Reading on bench/pong
//       (with L: L ms after the Pose arrived, sleeping until then, as a hand-written delay node would)
//   swarm-bench-raw ping --domain D --count K [--delay-ms L]
//       K round trips; prints {"median_us","p99_us","samples","rss_mb"} and, with L, the error of the
//       round trip against L: {"abs_error_p50_us","abs_error_p99_us"}
//   swarm-bench-raw mesh --domain D --n N --id I --ready-file F
//       one participant of N: writes one transient-local sample keyed by I and, once it has seen
//       the other N-1, writes F ({"ready_s","rss_mb"}); then idles until SIGTERM. The start-up
//       pattern of `swarm run` (every process matches every other's pose), in plain DDS.
//   swarm-bench-raw world --domain D --n N --count K [--rate-hz R]
//       the lock-step pattern in plain DDS: writes tick k on bench/tick (transient-local), waits for
//       the pose of step k from each of the N `agent` processes, then writes tick k+1; prints
//       {"steps_per_s","steps","rss_mb"}. With --rate-hz R the ticks come every 1/R s instead (the
//       wall-clock pattern) and a reply of step k that is not in before tick k+1 is a miss; prints
//       {"agent_steps","misses","misses_per_10k"}.
//   swarm-bench-raw agent --domain D --id I     answers every tick k with its pose of step k
//
// --receive listener|waitset (ping, pong, world, agent): where a sample is taken. listener (the
// default): in Cyclone's receive thread, which answers it from there (ddsperf's listener mode, the
// fastest path the machine has); waitset: by the main thread, woken from a wait set.
//
// Reliable QoS throughout; ping/pong keep last 1, volatile; mesh keep last 1, transient-local.
// The DDS configuration is CYCLONEDDS_URI (swarm bench exports the shipped loopback-only file).
#include <dds/dds.h>

#include <signal.h>
#include <unistd.h>
#include "swarm/core/quantile.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "swarm.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;

double rss_mb() {
  std::ifstream f("/proc/self/statm");
  long total = 0, rss = 0;
  f >> total >> rss;
  return static_cast<double>(rss) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

[[noreturn]] void die(const char* what, dds_return_t rc) {
  std::fprintf(stderr, "swarm-bench-raw: %s: %s\n", what, dds_strretcode(rc));
  std::exit(1);
}
dds_entity_t ok(dds_entity_t e, const char* what) {
  if (e < 0) die(what, e);
  return e;
}

dds_qos_t* make_qos(bool transient_local) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  return q;
}

struct Args {
  std::string mode;
  int domain = 0;
  int count = 2000;
  int warmup = 200;
  int n = 2;
  int id = 0;
  std::string ready_file;
  double rate_hz = 0.0;
  double delay_ms = 0.0;
  bool listener = true;  // --receive listener|waitset
};

Args parse(int argc, char** argv) {
  Args a;
  if (argc < 2) {
    std::fprintf(
        stderr,
        "usage: swarm-bench-raw ping|pong|mesh|world|agent --domain D [--count K] [--n N --id I --ready-file F] [--rate-hz R] "
        "[--receive listener|waitset]\n");
    std::exit(2);
  }
  a.mode = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--domain")
      a.domain = std::atoi(v.c_str());
    else if (k == "--count")
      a.count = std::atoi(v.c_str());
    else if (k == "--warmup")
      a.warmup = std::atoi(v.c_str());
    else if (k == "--n")
      a.n = std::atoi(v.c_str());
    else if (k == "--id")
      a.id = std::atoi(v.c_str());
    else if (k == "--ready-file")
      a.ready_file = v;
    else if (k == "--rate-hz")
      a.rate_hz = std::atof(v.c_str());
    else if (k == "--delay-ms")
      a.delay_ms = std::atof(v.c_str());
    else if (k == "--receive" && (v == "listener" || v == "waitset"))
      a.listener = v == "listener";
    else if (k == "--receive") {
      std::fprintf(stderr, "swarm-bench-raw: --receive must be listener or waitset, not %s\n", v.c_str());
      std::exit(2);
    } else {
      std::fprintf(stderr, "swarm-bench-raw: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  if (a.mode != "ping" && a.mode != "pong" && a.mode != "mesh" && a.mode != "world" && a.mode != "agent") {
    std::fprintf(stderr, "swarm-bench-raw: mode must be ping, pong, mesh, world or agent, not %s\n", a.mode.c_str());
    std::exit(2);
  }
  return a;
}

// Runs `on_data` in the thread that delivered a sample to `reader` (Cyclone's receive thread).
// The returned listener stays set until the participant goes.
void listen(dds_entity_t reader, std::function<void()>& on_data) {
  dds_listener_t* l = dds_create_listener(&on_data);
  dds_lset_data_available(l, [](dds_entity_t, void* arg) { (*static_cast<std::function<void()>*>(arg))(); });
  ok(dds_set_listener(reader, l), "set listener");
  dds_delete_listener(l);
}

// Until SIGINT/SIGTERM: `answer` runs in the receive thread (listener) or here, woken by `ws`.
void serve(const Args& a, dds_entity_t reader, dds_entity_t ws, std::function<void()> answer) {
  if (a.listener) {
    listen(reader, answer);
    answer();  // what arrived before the listener
    while (!g_stop) dds_sleepfor(DDS_MSECS(50));
    ok(dds_set_listener(reader, nullptr), "unset listener");
    return;
  }
  while (!g_stop) {
    dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
    answer();
  }
}

int run_pong(const Args& a) {
  const dds_entity_t pp = ok(dds_create_participant(a.domain, nullptr, nullptr), "participant");
  dds_qos_t* q = make_qos(false);
  const dds_entity_t tping = ok(dds_create_topic(pp, &swarm_msg_Pose_desc, "bench/ping", q, nullptr), "topic");
  const dds_entity_t tpong = ok(dds_create_topic(pp, &swarm_msg_Reading_desc, "bench/pong", q, nullptr), "topic");
  const dds_entity_t rd = ok(dds_create_reader(pp, tping, q, nullptr), "reader");
  const dds_entity_t wr = ok(dds_create_writer(pp, tpong, q, nullptr), "writer");
  dds_delete_qos(q);
  const dds_entity_t ws = ok(dds_create_waitset(pp), "waitset");
  const dds_entity_t rc = ok(dds_create_readcondition(rd, DDS_ANY_STATE), "readcondition");
  ok(dds_waitset_attach(ws, rc, 0), "attach");
  swarm_msg_Reading reply;
  std::memset(&reply, 0, sizeof reply);
  serve(a, rd, ws, [&] {
    swarm_msg_Pose pose;
    void* samples[1] = {&pose};
    dds_sample_info_t info[1];
    while (dds_take(rd, samples, info, 1, 1) > 0) {
      if (!info[0].valid_data) continue;
      if (a.delay_ms > 0.0)
        std::this_thread::sleep_until(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                         std::chrono::duration<double, std::milli>(a.delay_ms)));
      reply.agent_id = pose.agent_id;
      reply.step = pose.step;
      reply.position = pose.position;
      reply.value = pose.time_s;
      dds_write(wr, &reply);
    }
  });
  dds_delete(pp);
  return 0;
}

int run_ping(const Args& a) {
  const dds_entity_t pp = ok(dds_create_participant(a.domain, nullptr, nullptr), "participant");
  dds_qos_t* q = make_qos(false);
  const dds_entity_t tping = ok(dds_create_topic(pp, &swarm_msg_Pose_desc, "bench/ping", q, nullptr), "topic");
  const dds_entity_t tpong = ok(dds_create_topic(pp, &swarm_msg_Reading_desc, "bench/pong", q, nullptr), "topic");
  const dds_entity_t wr = ok(dds_create_writer(pp, tping, q, nullptr), "writer");
  const dds_entity_t rd = ok(dds_create_reader(pp, tpong, q, nullptr), "reader");
  dds_delete_qos(q);
  const dds_entity_t ws = ok(dds_create_waitset(pp), "waitset");
  const dds_entity_t rc = ok(dds_create_readcondition(rd, DDS_ANY_STATE), "readcondition");
  ok(dds_waitset_attach(ws, rc, 0), "attach");
  // Wait until both directions are matched.
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  for (;;) {
    dds_publication_matched_status_t pm{};
    dds_subscription_matched_status_t sm{};
    dds_get_publication_matched_status(wr, &pm);
    dds_get_subscription_matched_status(rd, &sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    if (Clock::now() > deadline || g_stop) {
      std::fprintf(stderr, "swarm-bench-raw: the pong process did not match within 20 s\n");
      return 1;
    }
    dds_sleepfor(DDS_MSECS(5));
  }
  swarm_msg_Pose pose;
  std::memset(&pose, 0, sizeof pose);
  std::vector<double> rtt, err;
  rtt.reserve(static_cast<std::size_t>(a.count));
  int lost = 0;
  const int total = a.warmup + a.count;
  // k: the round trip in flight; t0: when its ping went out. Under mu in listener mode.
  int k = 0;
  auto t0 = Clock::now();
  std::mutex mu;
  std::condition_variable cv;
  const auto send = [&] {
    pose.step = static_cast<uint64_t>(k);
    t0 = Clock::now();
    dds_write(wr, &pose);
  };
  const auto done = [&](bool got) {
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (!got)
      ++lost;
    else if (k >= a.warmup) {
      rtt.push_back(us);
      err.push_back(std::abs(us - a.delay_ms * 1000.0));
    }
    ++k;
  };
  // True when the reply of round trip k was among the samples taken.
  const auto take_reply = [&] {
    bool got = false;
    swarm_msg_Reading r;
    std::memset(&r, 0, sizeof r);
    void* samples[1] = {&r};
    dds_sample_info_t info[1];
    while (dds_take(rd, samples, info, 1, 1) > 0)
      if (info[0].valid_data && r.step == pose.step) got = true;
    return got;
  };
  if (a.listener) {
    // The next ping goes out from the thread that took the reply (ddsperf's ping listener mode).
    std::function<void()> on_reply = [&] {
      std::lock_guard<std::mutex> l(mu);
      if (k >= total || !take_reply()) return;
      done(true);
      if (k < total)
        send();
      else
        cv.notify_one();  // (only the end: a wake-up per round trip would put this thread on the chain)
    };
    listen(rd, on_reply);
    std::unique_lock<std::mutex> l(mu);
    send();
    while (k < total && !g_stop) {
      const int before = k;
      if (cv.wait_for(l, std::chrono::seconds(1), [&] { return k >= total; })) break;
      if (k == before) {  // no reply for 1 s: lost
        done(false);
        if (k < total) send();
      }
    }
    l.unlock();
    ok(dds_set_listener(rd, nullptr), "unset listener");
  } else {
    for (; k < total && !g_stop;) {
      send();
      bool got = false;
      while (!got && Clock::now() - t0 < std::chrono::seconds(1)) {
        dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(200));
        got = take_reply();
      }
      done(got);
    }
  }
  const auto pct = [](const std::vector<double>& v, double p) { return swarm::core::quantile(v, p).value_or(0.0); };
  std::printf(
      "{\"median_us\": %.2f, \"p99_us\": %.2f, \"abs_error_p50_us\": %.2f, \"abs_error_p99_us\": %.2f, "
      "\"samples\": %zu, \"lost\": %d, \"rss_mb\": %.2f}\n",
      pct(rtt, 0.5), pct(rtt, 0.99), pct(err, 0.5), pct(err, 0.99), rtt.size(), lost, rss_mb());
  dds_delete(pp);
  return rtt.empty() ? 1 : 0;
}

int run_mesh(const Args& a) {
  const auto t0 = Clock::now();
  const dds_entity_t pp = ok(dds_create_participant(a.domain, nullptr, nullptr), "participant");
  dds_qos_t* q = make_qos(true);
  const dds_entity_t t = ok(dds_create_topic(pp, &swarm_msg_Pose_desc, "bench/mesh", q, nullptr), "topic");
  const dds_entity_t wr = ok(dds_create_writer(pp, t, q, nullptr), "writer");
  const dds_entity_t rd = ok(dds_create_reader(pp, t, q, nullptr), "reader");
  dds_delete_qos(q);
  const dds_entity_t ws = ok(dds_create_waitset(pp), "waitset");
  const dds_entity_t rc = ok(dds_create_readcondition(rd, DDS_ANY_STATE), "readcondition");
  ok(dds_waitset_attach(ws, rc, 0), "attach");
  swarm_msg_Pose me;
  std::memset(&me, 0, sizeof me);
  me.agent_id = static_cast<uint32_t>(a.id);
  dds_write(wr, &me);
  std::set<uint32_t> seen;
  bool ready = false;
  while (!g_stop) {
    dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(50));
    swarm_msg_Pose p;
    void* samples[1] = {&p};
    dds_sample_info_t info[1];
    while (dds_take(rd, samples, info, 1, 1) > 0)
      if (info[0].valid_data && p.agent_id != me.agent_id) seen.insert(p.agent_id);
    if (!ready && static_cast<int>(seen.size()) >= a.n - 1) {
      ready = true;
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      const std::string tmp = a.ready_file + ".tmp";
      if (std::FILE* f = std::fopen(tmp.c_str(), "w")) {
        std::fprintf(f, "{\"ready_s\": %.4f, \"rss_mb\": %.2f}\n", s, rss_mb());
        std::fclose(f);
        std::rename(tmp.c_str(), a.ready_file.c_str());
      }
    }
  }
  if (!ready) std::fprintf(stderr, "swarm-bench-raw mesh %d: saw %zu of %d others\n", a.id, seen.size(), a.n - 1);
  dds_delete(pp);
  return 0;
}
// The lock-step and wall-clock patterns: one world, N agents. Ticks keep last 1 transient-local
// (a late agent sees the current step, as with swarm/clock); poses keep last 1 per agent (keyed).
struct Tick {
  dds_entity_t pp, ticks, poses, ws;
};
Tick open_tick_topics(int domain, bool world) {
  Tick t{};
  t.pp = ok(dds_create_participant(domain, nullptr, nullptr), "participant");
  dds_qos_t* tl = make_qos(true);
  dds_qos_t* vol = make_qos(false);
  const dds_entity_t ttick = ok(dds_create_topic(t.pp, &swarm_msg_Pose_desc, "bench/tick", tl, nullptr), "topic");
  const dds_entity_t tpose = ok(dds_create_topic(t.pp, &swarm_msg_Pose_desc, "bench/step", vol, nullptr), "topic");
  t.ticks = world ? ok(dds_create_writer(t.pp, ttick, tl, nullptr), "writer")
                  : ok(dds_create_reader(t.pp, ttick, tl, nullptr), "reader");
  t.poses = world ? ok(dds_create_reader(t.pp, tpose, vol, nullptr), "reader")
                  : ok(dds_create_writer(t.pp, tpose, vol, nullptr), "writer");
  dds_delete_qos(tl);
  dds_delete_qos(vol);
  t.ws = ok(dds_create_waitset(t.pp), "waitset");
  const dds_entity_t rd = world ? t.poses : t.ticks;
  ok(dds_waitset_attach(t.ws, ok(dds_create_readcondition(rd, DDS_ANY_STATE), "readcondition"), 0), "attach");
  return t;
}

int run_agent(const Args& a) {
  const Tick t = open_tick_topics(a.domain, false);
  swarm_msg_Pose me;
  std::memset(&me, 0, sizeof me);
  me.agent_id = static_cast<uint32_t>(a.id);
  serve(a, t.ticks, t.ws, [&] {
    swarm_msg_Pose tick;
    void* samples[1] = {&tick};
    dds_sample_info_t info[1];
    while (dds_take(t.ticks, samples, info, 1, 1) > 0) {
      if (!info[0].valid_data) continue;
      me.step = tick.step;
      dds_write(t.poses, &me);
    }
  });
  dds_delete(t.pp);
  return 0;
}

int run_world(const Args& a) {
  const Tick t = open_tick_topics(a.domain, true);
  swarm_msg_Pose tick;
  std::memset(&tick, 0, sizeof tick);
  // Step 0 is the start-up: re-sent until every agent has answered it (not timed).
  std::set<uint32_t> answered;
  const auto take_replies = [&](uint64_t step, std::set<uint32_t>& who) {
    swarm_msg_Pose p;
    void* samples[1] = {&p};
    dds_sample_info_t info[1];
    while (dds_take(t.poses, samples, info, 1, 1) > 0)
      if (info[0].valid_data && p.step == step) who.insert(p.agent_id);
  };
  const auto start_deadline = Clock::now() + std::chrono::seconds(120);
  // (An agent that gets tick 0 before its writer has matched this reader answers into the void.)
  auto resend = Clock::now();
  while (static_cast<int>(answered.size()) < a.n) {
    if (g_stop || Clock::now() > start_deadline) {
      std::fprintf(stderr, "swarm-bench-raw: only %zu of %d agents answered step 0 (%s)\n", answered.size(), a.n,
                   g_stop ? "stopped" : "120 s");
      return 1;
    }
    if (Clock::now() >= resend) {
      dds_write(t.ticks, &tick);
      resend = Clock::now() + std::chrono::milliseconds(200);
    }
    dds_waitset_wait(t.ws, nullptr, 0, DDS_MSECS(50));
    take_replies(0, answered);
  }
  if (a.rate_hz <= 0.0 && a.listener) {  // lock-step, the next tick from the thread that took the last pose
    std::mutex mu;
    std::condition_variable cv;
    std::set<uint32_t> got;
    int k = 1;
    std::function<void()> on_pose = [&] {
      std::lock_guard<std::mutex> l(mu);
      if (k > a.count) return;
      take_replies(tick.step, got);
      if (static_cast<int>(got.size()) < a.n) return;
      got.clear();
      if (++k <= a.count) {
        tick.step = static_cast<uint64_t>(k);
        dds_write(t.ticks, &tick);
      } else {
        cv.notify_one();  // (only the end, as in ping)
      }
    };
    std::unique_lock<std::mutex> l(mu);
    listen(t.poses, on_pose);
    const auto t0 = Clock::now();
    tick.step = 1;
    dds_write(t.ticks, &tick);
    while (k <= a.count && !g_stop) {
      const int before = k;
      if (!cv.wait_for(l, std::chrono::seconds(10), [&] { return k > a.count; }) && k == before) {
        std::fprintf(stderr, "swarm-bench-raw: step %d: %zu of %d agents answered within 10 s\n", k, got.size(), a.n);
        return 1;
      }
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    l.unlock();
    ok(dds_set_listener(t.poses, nullptr), "unset listener");
    std::printf("{\"steps_per_s\": %.2f, \"steps\": %d, \"agents\": %d, \"rss_mb\": %.2f}\n", (k - 1) / s, k - 1, a.n,
                rss_mb());
  } else if (a.rate_hz <= 0.0) {  // lock-step, from a wait set
    const auto t0 = Clock::now();
    int k = 1;
    for (; k <= a.count && !g_stop; ++k) {
      tick.step = static_cast<uint64_t>(k);
      dds_write(t.ticks, &tick);
      std::set<uint32_t> got;
      const auto limit = Clock::now() + std::chrono::seconds(10);
      while (static_cast<int>(got.size()) < a.n && Clock::now() < limit && !g_stop) {
        dds_waitset_wait(t.ws, nullptr, 0, DDS_MSECS(100));
        take_replies(tick.step, got);
      }
      if (static_cast<int>(got.size()) < a.n) {
        std::fprintf(stderr, "swarm-bench-raw: step %d: %zu of %d agents answered within 10 s\n", k, got.size(), a.n);
        return 1;
      }
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("{\"steps_per_s\": %.2f, \"steps\": %d, \"agents\": %d, \"rss_mb\": %.2f}\n", (k - 1) / s, k - 1, a.n,
                rss_mb());
  } else {  // wall clock: a tick every period, whoever is late
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / a.rate_hz));
    long misses = 0, judged = 0;
    auto next = Clock::now();
    for (int k = 1; k <= a.count && !g_stop; ++k) {
      tick.step = static_cast<uint64_t>(k);
      dds_write(t.ticks, &tick);
      next += period;
      std::set<uint32_t> got;
      while (Clock::now() < next) {
        const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(next - Clock::now()).count();
        dds_waitset_wait(t.ws, nullptr, 0, left > 0 ? left : 0);
        take_replies(tick.step, got);
      }
      judged += a.n;
      misses += a.n - static_cast<long>(got.size());
    }
    std::printf(
        "{\"agent_steps\": %ld, \"misses\": %ld, \"misses_per_10k\": %.2f, \"agents\": %d, \"rate_hz\": %.1f}\n",
        judged, misses, judged ? 1e4 * static_cast<double>(misses) / static_cast<double>(judged) : 0.0, a.n, a.rate_hz);
  }
  dds_delete(t.pp);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  if (a.mode == "pong") return run_pong(a);
  if (a.mode == "ping") return run_ping(a);
  if (a.mode == "world") return run_world(a);
  if (a.mode == "agent") return run_agent(a);
  return run_mesh(a);
}
