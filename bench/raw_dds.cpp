// swarm-bench-raw: the raw Cyclone DDS baseline of `swarm bench`, written against the C API only
// (no swarm_dds wrapper, no partitions, no swarm process logic), with the same generated types
// (swarm::msg::Pose and Reading) that swarm's topics carry, so that every swarm figure can be
// printed beside the figure of the same pattern in plain DDS, measured in the same run.
//
//   swarm-bench-raw pong --domain D               answers every Pose on bench/ping with a Reading on bench/pong
//   swarm-bench-raw ping --domain D --count K     K round trips; prints {"median_us","p99_us","samples","rss_mb"}
//   swarm-bench-raw mesh --domain D --n N --id I --ready-file F
//       one participant of N: writes one transient-local sample keyed by I and, once it has seen
//       the other N-1, writes F ({"ready_s","rss_mb"}); then idles until SIGTERM. The start-up
//       pattern of `swarm run` (every process matches every other's pose), in plain DDS.
//
// Reliable QoS throughout; ping/pong keep last 1, volatile; mesh keep last 1, transient-local.
// The DDS configuration is CYCLONEDDS_URI (swarm bench exports the shipped loopback-only file).
#include <dds/dds.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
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
};

Args parse(int argc, char** argv) {
  Args a;
  if (argc < 2) {
    std::fprintf(stderr, "usage: swarm-bench-raw ping|pong|mesh --domain D [--count K] [--n N --id I --ready-file F]\n");
    std::exit(2);
  }
  a.mode = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--domain") a.domain = std::atoi(v.c_str());
    else if (k == "--count") a.count = std::atoi(v.c_str());
    else if (k == "--warmup") a.warmup = std::atoi(v.c_str());
    else if (k == "--n") a.n = std::atoi(v.c_str());
    else if (k == "--id") a.id = std::atoi(v.c_str());
    else if (k == "--ready-file") a.ready_file = v;
    else {
      std::fprintf(stderr, "swarm-bench-raw: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  if (a.mode != "ping" && a.mode != "pong" && a.mode != "mesh") {
    std::fprintf(stderr, "swarm-bench-raw: mode must be ping, pong or mesh, not %s\n", a.mode.c_str());
    std::exit(2);
  }
  return a;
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
  while (!g_stop) {
    dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
    swarm_msg_Pose pose;
    void* samples[1] = {&pose};
    dds_sample_info_t info[1];
    while (dds_take(rd, samples, info, 1, 1) > 0) {
      if (!info[0].valid_data) continue;
      reply.agent_id = pose.agent_id;
      reply.step = pose.step;
      reply.position = pose.position;
      reply.value = pose.time_s;
      dds_write(wr, &reply);
    }
  }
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
  std::vector<double> rtt;
  rtt.reserve(static_cast<std::size_t>(a.count));
  int lost = 0;
  for (int k = 0; k < a.warmup + a.count && !g_stop; ++k) {
    pose.step = static_cast<uint64_t>(k);
    const auto t0 = Clock::now();
    dds_write(wr, &pose);
    bool got = false;
    while (!got && Clock::now() - t0 < std::chrono::seconds(1)) {
      dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(200));
      swarm_msg_Reading r;
      std::memset(&r, 0, sizeof r);
      void* samples[1] = {&r};
      dds_sample_info_t info[1];
      while (dds_take(rd, samples, info, 1, 1) > 0)
        if (info[0].valid_data && r.step == pose.step) got = true;
    }
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (!got) ++lost;
    else if (k >= a.warmup) rtt.push_back(us);
  }
  std::sort(rtt.begin(), rtt.end());
  const auto pct = [&](double p) {
    return rtt.empty() ? 0.0 : rtt[std::min(rtt.size() - 1, static_cast<std::size_t>(p * static_cast<double>(rtt.size())))];
  };
  std::printf("{\"median_us\": %.2f, \"p99_us\": %.2f, \"samples\": %zu, \"lost\": %d, \"rss_mb\": %.2f}\n", pct(0.5),
              pct(0.99), rtt.size(), lost, rss_mb());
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
  dds_delete(pp);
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
  return run_mesh(a);
}
