#include "swarm/bench/bench.hpp"

#include <dds/version.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "idle.hpp"
#include "probes.hpp"
#include "stats.hpp"
#include "swarm/bench/ddsperf.hpp"
#include "swarm/dds/config.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/launcher/supervisor.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/security/credentials.hpp"

namespace swarm::bench {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

json read_json(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return nullptr;
  json j = json::parse(f, nullptr, false);
  return j.is_discarded() ? json(nullptr) : j;
}

// The last line of a file that parses as a JSON object (a tool's result line).
// The first executable called `name` on PATH; "" when there is none.
std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && ::access((fs::path(dir) / name).c_str(), X_OK) == 0) return (fs::path(dir) / name).string();
  return "";
}

// Polls `sup` until its child `name` has exited (true), or the bench is interrupted or `timeout`
// has passed (false).
bool wait_for_child(launcher::Supervisor& sup, const std::string& name, std::chrono::duration<double> timeout) {
  for (const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
       Clock::now() < deadline;) {
    for (const auto& e : sup.poll())
      if (e.name == name) return true;
    if (runtime::stop_requested()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

json last_json_line(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  json last = nullptr;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] != '{') continue;
    json j = json::parse(line, nullptr, false);
    if (!j.is_discarded()) last = j;
  }
  return last;
}

double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = 0.0;
  f >> l;
  return l;
}

json ratio(double swarm, double raw) { return raw > 0.0 ? json(swarm / raw) : json(nullptr); }

// Everything the benchmarks share: where runs go, where the executables are, which DDS
// configuration every process gets.
class Bench {
 public:
  explicit Bench(const BenchOptions& o) : opts_(o) {
    if (opts_.out_dir.empty()) {
      const std::time_t t = std::time(nullptr);
      char stamp[32];
      std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&t));
      opts_.out_dir = std::string("runs/bench-") + stamp;
    }
    dir_ = opts_.out_dir;
    fs::create_directories(dir_);
    bin_ = runtime::executable_dir();
    if (const char* u = std::getenv("CYCLONEDDS_URI"); u && *u) user_uri_ = u;
    shipped_uri_ = "file://" + runtime::share_path("deploy/cyclonedds.xml");
  }

  bool want(const std::string& what) const { return opts_.only.empty() || opts_.only.count(what) > 0; }
  void say(const std::string& s) const {
    if (opts_.progress) opts_.progress(s);
  }
  const BenchOptions& opts() const { return opts_; }
  const fs::path& dir() const { return dir_; }

  // The DDS config of the bench's own participants and children: the user's, or the shipped one
  // sized to a run of `processes` (dds::sizing_fragment, as `swarm run` does).
  std::string uri_for(int processes) const {
    if (user_uri_) return *user_uri_;
    return shipped_uri_ + "," + dds::sizing_fragment(processes);
  }

  std::string scenario(const std::string& name, int agents, const std::string& clock, int max_steps, double latency_ms,
                       int per_process = 1) const {
    const double side = std::max(2.0, std::sqrt(agents / 3.0));
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream f(p);
    f << "# written by swarm bench\n"
      << "name: " << name << "\n"
      << "description: swarm bench, " << agents << " agents\n"
      << "seed: 1\n"
      << "field: {kind: bowl, center: [10, 10], weights: [1, 2]}\n"
      << "noise: {kind: none}\n"
      << "latency: {kind: constant, ms: " << latency_ms << "}\n"
      << "agents: {count: " << agents << ", region: {min: [0, 0], max: [" << side << ", " << side
      << "]}, max_step: 0.01" << (per_process > 1 ? ", per_process: " + std::to_string(per_process) : std::string())
      << "}\n"
      << "strategy: {type: gradient, step: 0.001, perturbation: 0.0001}\n"
      << "clock: " << clock << "\n"
      << "stop: {max_steps: " << max_steps << ", distance_tolerance: 0.0001}\n"
      << "on_agent_exit: continue\n";
    return p.string();
  }

  launcher::ChildSpec child(const std::string& name, std::vector<std::string> argv, int processes) const {
    launcher::ChildSpec c;
    c.name = name;
    c.argv = std::move(argv);
    c.stdout_path = (dir_ / (name + ".out")).string();
    c.stderr_path = (dir_ / (name + ".err")).string();
    c.env = {"CYCLONEDDS_URI=" + uri_for(processes)};
    return c;
  }

  // ---- raw Cyclone DDS --------------------------------------------------------------------------
  // With delay_ms: the pong sleeps that long before it answers (the injected-latency pattern, (b)).
  json raw_pingpong(int count, double delay_ms = 0.0) const {
    runtime::DomainLease lease;
    const std::string d = std::to_string(lease.domain());
    launcher::Supervisor sup;
    const std::string delay = std::to_string(delay_ms);
    // Each pattern keeps its own logs: raw-ping.out, raw-ping-5ms.out, ...
    const std::string tag = delay_ms > 0.0 ? "-" + std::to_string(static_cast<int>(delay_ms)) + "ms" : "";
    sup.start(child("raw-pong" + tag, {bin_ + "/swarm-bench-raw", "pong", "--domain", d, "--delay-ms", delay}, 2));
    const std::string out = (dir_ / ("raw-ping" + tag + ".out")).string();
    fs::remove(out);
    std::vector<std::string> ping = {bin_ + "/swarm-bench-raw", "ping",       "--domain", d, "--count",
                                     std::to_string(count),     "--delay-ms", delay};
    if (delay_ms > 0.0) ping.insert(ping.end(), {"--warmup", "10"});
    sup.start(child("raw-ping" + tag, ping, 2));
    wait_for_child(sup, "raw-ping" + tag, std::chrono::seconds(120));
    sup.stop_all(std::chrono::milliseconds(2000));
    json r = last_json_line(out);
    if (!r.is_object())
      throw std::runtime_error("raw DDS ping-pong gave no result (see " + out + " and raw-ping" + tag + ".err)");
    return r;
  }

  // Cyclone's own ping-pong (ddsperf, Debian's cyclonedds-tools) for `seconds`, in `mode`
  // (listener: the sample is answered in the thread that received it; waitset: from an
  // application thread), with the run's configuration: the machine's best round trip.
  json ddsperf_pingpong(double seconds, const std::string& mode) const {
    const std::string exe = find_in_path("ddsperf");
    if (exe.empty()) return {{"error", "ddsperf not found on PATH (Debian's cyclonedds-tools installs it)"}};
    runtime::DomainLease lease;
    const std::string d = std::to_string(lease.domain());
    const std::string secs = std::to_string(static_cast<int>(std::ceil(seconds)));
    const std::string pong_secs = std::to_string(static_cast<int>(std::ceil(seconds)) + 5);
    launcher::Supervisor sup;
    sup.start(child("ddsperf-pong-" + mode, {exe, "-i", d, "-D", pong_secs, "pong", mode}, 2));
    const std::string name = "ddsperf-ping-" + mode;
    sup.start(child(name, {exe, "-i", d, "-D", secs, "ping", mode}, 2));
    const bool done = wait_for_child(sup, name, std::chrono::duration<double>(seconds + 30.0));
    sup.stop_all(std::chrono::milliseconds(2000));
    std::ifstream f(dir_ / (name + ".out"));
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    json r = parse_ddsperf_ping(text);
    if (!done && !r.contains("error")) r["warning"] = "ddsperf ping did not end in time";
    if (r.contains("error"))
      r["error"] = r["error"].get<std::string>() + " (see " + (dir_ / (name + ".out")).string() + ")";
    return r;
  }

  // N plain-DDS processes that must each see every other's transient-local sample, all started at once.
  json raw_mesh(int n, double timeout_s) const {
    runtime::DomainLease lease;
    const std::string d = std::to_string(lease.domain());
    const fs::path mdir = dir_ / ("raw-mesh-" + std::to_string(n));
    fs::create_directories(mdir);
    for (const auto& e : fs::directory_iterator(mdir)) fs::remove(e.path());
    launcher::Supervisor sup;
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) {
      launcher::ChildSpec c =
          child("raw-mesh",
                {bin_ + "/swarm-bench-raw", "mesh", "--domain", d, "--n", std::to_string(n), "--id", std::to_string(i),
                 "--ready-file", (mdir / (std::to_string(i) + ".ready")).string()},
                n);
      c.stdout_path = c.stderr_path = (mdir / "mesh.log").string();
      sup.start(c);
    }
    int ready = 0;
    double ready_s = 0.0;
    while (since(t0) < timeout_s && !runtime::stop_requested()) {
      ready = 0;
      for (int i = 0; i < n; ++i) ready += fs::exists(mdir / (std::to_string(i) + ".ready")) ? 1 : 0;
      if (ready == n) {
        ready_s = since(t0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::vector<double> rss;
    for (int i = 0; i < n; ++i) {
      const json j = read_json(mdir / (std::to_string(i) + ".ready"));
      if (j.is_object()) rss.push_back(j.value("rss_mb", 0.0));
    }
    sup.stop_all(std::chrono::milliseconds(3000));
    return {{"processes", n},
            {"ready_s", ready == n ? json(ready_s) : json(nullptr)},
            {"ready", ready},
            {"timeout_s", timeout_s},
            {"rss_mb", rss.empty() ? json(nullptr) : json(quantile(rss, 0.5))}};
  }

  // One raw `world` and N raw `agent` processes: the lock-step pattern (rate_hz 0) or the
  // wall-clock one, in plain DDS. Returns the world's result line (or {"error": ...}).
  json raw_world(int n, int steps, double rate_hz) const {
    runtime::DomainLease lease;
    const std::string d = std::to_string(lease.domain());
    const std::string tag =
        "raw-world-" + std::to_string(n) + (rate_hz > 0 ? "-" + std::to_string(static_cast<int>(rate_hz)) + "hz" : "");
    launcher::Supervisor sup;
    for (int i = 0; i < n; ++i) {
      launcher::ChildSpec c =
          child(tag + "-agent", {bin_ + "/swarm-bench-raw", "agent", "--domain", d, "--id", std::to_string(i)}, n + 1);
      c.name = tag + "-agent-" + std::to_string(i);
      c.stdout_path = c.stderr_path = (dir_ / (tag + "-agents.log")).string();
      sup.start(c);
    }
    const std::string out = (dir_ / (tag + ".out")).string();
    fs::remove(out);
    std::vector<std::string> argv = {bin_ + "/swarm-bench-raw", "world",   "--domain",           d, "--n",
                                     std::to_string(n),         "--count", std::to_string(steps)};
    if (rate_hz > 0) argv.insert(argv.end(), {"--rate-hz", std::to_string(rate_hz)});
    sup.start(child(tag, argv, n + 1));
    wait_for_child(sup, tag, std::chrono::seconds(300));
    sup.stop_all(std::chrono::milliseconds(3000));
    const json r = last_json_line(out);
    return r.is_object()
               ? r
               : json{{"error", "swarm-bench-raw world gave no result (see " + out + " and " + tag + ".err)"}};
  }

  // ---- swarm: the field service answering one probe agent ----------------------------------------
  // `secure`: both with DDS Security (credentials made in RUN/security, as `swarm run --secure`).
  RoundTrips field_service_round_trips(const std::string& name, double latency_ms, int samples, int warmup,
                                       bool secure = false,
                                       security::DataProtection data = security::DataProtection::encrypt) const {
    runtime::DomainLease lease;
    const std::string sc = scenario(name, 1, "{mode: wallclock, rate_hz: 1}", 1000000, latency_ms);
    const fs::path run_dir = dir_ / name;
    fs::remove_all(run_dir);
    fs::create_directories(run_dir);
    std::optional<security::RunCredentials> creds;
    if (secure)
      creds.emplace(
          security::RunCredentials::create(run_dir / "security", lease.domain(), {"field_service", "agent-0"}, data));
    const auto uri = [&](const std::string& who) {
      return creds ? uri_for(2) + ",file://" + creds->config_file(who).string() : uri_for(2);
    };
    launcher::Supervisor sup;
    launcher::ChildSpec world = child(
        name + "-field_service",
        {bin_ + "/swarm-field-service", "--scenario", sc, "--agents", "1", "--seed", "1", "--run-dir", run_dir.string(),
         "--log-level", "info", "--domain", std::to_string(lease.domain()), "--start-timeout", "60"},
        2);
    if (secure) {
      world.argv.insert(world.argv.end(), {"--security", "secure"});
      world.env = {"CYCLONEDDS_URI=" + uri("field_service")};
    }
    sup.start(world);
    RoundTrips r;
    try {
      r = pose_reading_round_trips(lease.domain(), uri("agent-0"), samples, warmup, latency_ms, secure);
    } catch (...) {
      sup.stop_all(std::chrono::milliseconds(3000));
      throw;
    }
    sup.stop_all(std::chrono::milliseconds(5000));
    return r;
  }

  // ---- swarm run --------------------------------------------------------------------------------
  launcher::RunOutcome run(const std::string& scenario_path, const std::string& name, std::optional<int> domain,
                           bool secure = false) const {
    launcher::RunOptions o;
    o.secure = secure;
    o.scenario = scenario_path;
    o.out_dir = (dir_ / name).string();
    fs::remove_all(o.out_dir);
    o.json = true;
    o.quiet = true;
    o.start_timeout_s = 170.0;
    o.domain = domain;
    // (`swarm run` sizes the shipped config itself when CYCLONEDDS_URI is not set.)
    return launcher::run_scenario(o);
  }

  const std::string& bin() const { return bin_; }

 private:
  BenchOptions opts_;
  fs::path dir_;
  std::string bin_;
  std::optional<std::string> user_uri_;
  std::string shipped_uri_;
};

// Seconds of the day of a log line's "YYYY-MM-DDTHH:MM:SS.ffffff" stamp.
std::optional<double> stamp_seconds(const std::string& line) {
  static const std::regex re(R"(^\d{4}-\d{2}-\d{2}T(\d{2}):(\d{2}):(\d{2}\.\d+))");
  std::smatch m;
  if (!std::regex_search(line, m, re)) return std::nullopt;
  return std::stod(m[1]) * 3600.0 + std::stod(m[2]) * 60.0 + std::stod(m[3]);
}

// Steps per second of a lock-step run: the field service's steps between "all agents present"
// (the clock starts) and "stop at step K", from its log.
json lockstep_rate(const fs::path& run_dir) {
  std::ifstream f(run_dir / "field_service.log");
  std::string line;
  std::optional<double> t_start, t_stop;
  long steps = -1;
  static const std::regex stop_re(R"(stop at step (\d+))");
  while (std::getline(f, line)) {
    if (!t_start && line.find("agents present after") != std::string::npos) t_start = stamp_seconds(line);
    std::smatch m;
    if (std::regex_search(line, m, stop_re)) {
      t_stop = stamp_seconds(line);
      steps = std::stol(m[1]);
    }
  }
  if (!t_start || !t_stop || steps <= 0) return nullptr;
  double dt = *t_stop - *t_start;
  if (dt < 0) dt += 86400.0;
  return dt > 0 ? json(static_cast<double>(steps) / dt) : json(nullptr);
}

json startup_of(const json& summary) {
  const json& st = summary["startup"];
  return {{"ready_s", st["all_agents_ready_s"]},
          {"rss_mb", st["rss_mb_per_agent_median"]},
          {"rss_mb_max", st["rss_mb_per_agent_max"]},
          {"process_failures", summary["process_failures"].size()}};
}

}  // namespace

json run_bench(const BenchOptions& options) {
  Bench b(options);
  const bool quick = options.quick;
  json result = {{"quick", quick},
                 {"machine",
                  {{"cores", std::thread::hardware_concurrency()},
                   {"cyclonedds", DDS_VERSION},
                   {"load_average_at_start", load_average()}}},
                 {"bench_dir", b.dir().string()}};
  const auto t_all = Clock::now();

  // (a) pose -> reading round trip, beside raw DDS ping-pong.
  json raw = nullptr;
  if (b.want("roundtrip") || b.want("latency")) {
    b.say("raw Cyclone DDS ping-pong (two processes, reliable) ...");
    raw = b.raw_pingpong(quick ? 500 : 5000);
    result["raw_roundtrip_us"] = {{"median", raw["median_us"]}, {"p99", raw["p99_us"]}, {"samples", raw["samples"]}};
  }
  if (b.want("roundtrip")) {
    // The machine's limit: Cyclone's own ddsperf, both receive paths (listener: taken in the
    // receiving thread; waitset: handed to an application thread, as swarm's processes do).
    json limit = json::object();
    for (const std::string mode : {"listener", "waitset"}) {
      b.say("ddsperf ping/pong (Cyclone's own), " + mode + " ...");
      limit[mode] = b.ddsperf_pingpong(quick ? 3.0 : 10.0, mode);
    }
    result["ddsperf_roundtrip_us"] = limit;
    b.say("pose -> reading round trip through swarm-field-service ...");
    const RoundTrips rt = b.field_service_round_trips("roundtrip", 0.0, quick ? 500 : 5000, quick ? 50 : 200);
    const double med = quantile(rt.rtt_us, 0.5), p99 = quantile(rt.rtt_us, 0.99);
    result["roundtrip_us"] = {{"median", med}, {"p99", p99}, {"samples", rt.rtt_us.size()}, {"lost", rt.lost}};
    result["ratio_median"] = ratio(med, raw["median_us"].get<double>());
    result["ratio_p99"] = ratio(p99, raw["p99_us"].get<double>());
    const json& best = limit["listener"];
    if (best.contains("median_us")) {
      result["ratio_median_ddsperf"] = ratio(med, best["median_us"].get<double>());
      result["ratio_p99_ddsperf"] = ratio(p99, best["p99_us"].get<double>());
    }
  }

  // (b) injected latency accuracy.
  if (b.want("latency")) {
    json lat = json::object();
    for (const double ms : quick ? std::vector<double>{1.0} : std::vector<double>{1.0, 5.0, 50.0}) {
      b.say("injected latency " + std::to_string(static_cast<int>(ms)) + " ms ...");
      const int n = quick ? 100 : (ms >= 50.0 ? 100 : 500);
      const RoundTrips rt =
          b.field_service_round_trips("latency-" + std::to_string(static_cast<int>(ms)) + "ms", ms, n, 10);
      std::vector<double> err;
      for (double us : rt.rtt_us) err.push_back(std::abs(us - ms * 1000.0));
      const json raw_delay = b.raw_pingpong(n, ms);
      lat[std::to_string(static_cast<int>(ms)) + "ms"] = {
          {"configured_ms", ms},
          {"abs_error_us", {{"p50", quantile(err, 0.5)}, {"p99", quantile(err, 0.99)}}},
          {"raw_abs_error_us",
           {{"p50", raw_delay.value("abs_error_p50_us", json(nullptr))},
            {"p99", raw_delay.value("abs_error_p99_us", json(nullptr))}}},
          {"field_service_timer_error_us",
           {{"p50", quantile(rt.sched_err_us, 0.5)}, {"p99", quantile(rt.sched_err_us, 0.99)}}},
          {"samples", rt.rtt_us.size()},
          {"lost", rt.lost}};
    }
    result["latency_accuracy"] = lat;
  }

  // (c) lock-step steps per second, and (e) start-up and RSS, from the same runs.
  json lockstep = json::object(), startup = json::object();
  if (b.want("lockstep") || b.want("startup")) {
    std::vector<std::pair<int, int>> runs;  // agents, steps
    if (quick)
      runs = {{3, 100}, {16, 100}};
    else {
      if (b.want("lockstep")) runs = {{3, 500}, {16, 300}, {64, 100}, {128, 50}};
      if (b.want("startup")) {
        // Long enough for every agent to see every other's pose before its last step (the world
        // steps once it has every agent's first pose, not once the agents have met).
        if (!b.want("lockstep")) runs = {{16, 100}, {64, 60}, {128, 40}};
        runs.push_back({200, 30});
      }
    }
    for (const auto& [n, steps] : runs) {
      if (runtime::stop_requested()) break;
      b.say("swarm run: " + std::to_string(n) + " agents, lock-step, " + std::to_string(steps) + " steps ...");
      const std::string name = "lockstep-" + std::to_string(n);
      const double load0 = load_average();
      const auto out =
          b.run(b.scenario(name, n, "{mode: lockstep, dt: 0.1, step_timeout_s: 30}", steps, 0.0), name, std::nullopt);
      const json& s = out.summary;
      const std::string key = std::to_string(n);
      if (b.want("lockstep") && n != 200) {
        const json rate = lockstep_rate(b.dir() / name);
        b.say("raw Cyclone DDS lock-step: 1 world + " + key + " agent processes ...");
        const json raw = b.raw_world(n, quick ? 300 : 1000, 0.0);
        lockstep[key] = {{"agents", n},
                         {"steps", s["steps"]},
                         {"steps_per_s", rate},
                         {"raw_steps_per_s", raw.value("steps_per_s", json(nullptr))},
                         {"ratio", rate.is_number() && raw.value("steps_per_s", json(nullptr)).is_number()
                                       ? ratio(rate.get<double>(), raw["steps_per_s"].get<double>())
                                       : json(nullptr)},
                         {"reason", s["reason"]},
                         {"load_average_before", load0}};
        if (raw.contains("error")) lockstep[key]["raw_error"] = raw["error"];
      }
      if (b.want("startup") && n != 3) startup[key] = startup_of(s);
    }
  }
  if (!lockstep.empty()) result["lockstep"] = lockstep;

  // (h) pack mode (swarm run --agents-per-process K, docs/ARCHITECTURE.md "Pack mode"): the
  // lock-step run of (c) with K agents in each process, K = 1 beside it. --quick: one small pack
  // run, to check that it runs.
  if (b.want("pack")) {
    struct PackRun {
      int agents, per_process, steps;
    };
    const std::vector<PackRun> runs =
        quick ? std::vector<PackRun>{{16, 8, 50}}
              : std::vector<PackRun>{{128, 1, 50}, {128, 16, 50}, {1000, 16, 30}, {1000, 40, 30}};
    json pack = json::object();
    for (const PackRun& p : runs) {
      if (runtime::stop_requested()) break;
      const std::string key = std::to_string(p.agents) + "x" + std::to_string(p.per_process);
      b.say("swarm run: " + std::to_string(p.agents) + " agents, " + std::to_string(p.per_process) +
            " per process, lock-step, " + std::to_string(p.steps) + " steps ...");
      const std::string name = "pack-" + key;
      const double load0 = load_average();
      const auto out = b.run(
          b.scenario(name, p.agents, "{mode: lockstep, dt: 0.1, step_timeout_s: 30}", p.steps, 0.0, p.per_process),
          name, std::nullopt);
      const json& s = out.summary;
      pack[key] = {{"agents", p.agents},
                   {"agents_per_process", p.per_process},
                   {"processes", s.value("processes", json::object()).value("agent_processes", json(nullptr))},
                   {"steps", s["steps"]},
                   {"reason", s["reason"]},
                   {"steps_per_s", lockstep_rate(b.dir() / name)},
                   {"wall_time_s", s["wall_time_s"]},
                   {"load_average_before", load0}};
      pack[key].update(startup_of(s));
    }
    result["pack"] = pack;
  }

  // Raw DDS start-up beside (e): the same "everyone sees everyone's sample" pattern.
  if (!startup.empty()) {
    for (auto& [key, v] : startup.items()) {
      if (runtime::stop_requested()) break;
      const int n = std::stoi(key);
      b.say("raw Cyclone DDS: " + key + " processes, each matching every other's sample ...");
      const json r = b.raw_mesh(n, quick ? 20.0 : 60.0);
      v["raw"] = r;
      v["ratio_ready"] = v["ready_s"].is_number() && r["ready_s"].is_number()
                             ? ratio(v["ready_s"].get<double>(), r["ready_s"].get<double>())
                             : json(nullptr);
      v["ratio_rss"] = v["rss_mb"].is_number() && r["rss_mb"].is_number()
                           ? ratio(v["rss_mb"].get<double>(), r["rss_mb"].get<double>())
                           : json(nullptr);
    }
    result["startup"] = startup;
  }

  // (g) secure mode (docs/SECURITY.md): the round trip of (a) and the start-up of (e), plain and
  // secure, measured one after the other (--quick only with --only secure: CI's quick bench stays as it was).
  if (b.want("secure") && (!quick || options.only.count("secure") > 0)) {
    json sec = json::object();
    const int samples = quick ? 300 : 3000, warmup = quick ? 30 : 200;
    json rt = json::object();
    for (const bool secure : {false, true}) {
      const std::string mode = secure ? "secure" : "plain";
      b.say("pose -> reading round trip through swarm-field-service, " + mode + " ...");
      const RoundTrips r = b.field_service_round_trips("secure-roundtrip-" + mode, 0.0, samples, warmup, secure);
      rt[mode] = {{"median", quantile(r.rtt_us, 0.5)},
                  {"p99", quantile(r.rtt_us, 0.99)},
                  {"samples", r.rtt_us.size()},
                  {"lost", r.lost}};
    }
    // What the payload's protection costs: secure mode with the samples signed only, or neither
    // signed nor encrypted (discovery still encrypted, access control still on).
    for (const auto& [mode, data] : {std::pair{"secure_sign", security::DataProtection::sign},
                                     std::pair{"secure_none", security::DataProtection::none}}) {
      b.say(std::string("pose -> reading round trip through swarm-field-service, ") + mode + " ...");
      const RoundTrips r =
          b.field_service_round_trips(std::string("secure-roundtrip-") + mode, 0.0, samples, warmup, true, data);
      rt[mode] = {{"median", quantile(r.rtt_us, 0.5)},
                  {"p99", quantile(r.rtt_us, 0.99)},
                  {"samples", r.rtt_us.size()},
                  {"lost", r.lost}};
    }
    rt["ratio_median"] = ratio(rt["secure"]["median"].get<double>(), rt["plain"]["median"].get<double>());
    rt["ratio_p99"] = ratio(rt["secure"]["p99"].get<double>(), rt["plain"]["p99"].get<double>());
    sec["roundtrip_us"] = rt;
    json st = json::object();
    for (const int n : quick ? std::vector<int>{3} : std::vector<int>{16, 48}) {
      json row = json::object();
      for (const bool secure : {false, true}) {
        if (runtime::stop_requested()) break;
        const std::string mode = secure ? "secure" : "plain";
        b.say("swarm run: " + std::to_string(n) + " agents, lock-step, " + mode + " ...");
        const std::string name = "secure-startup-" + std::to_string(n) + "-" + mode;
        const auto out = b.run(b.scenario(name, n, "{mode: lockstep, dt: 0.1, step_timeout_s: 30}", 100, 0.0), name,
                               std::nullopt, secure);
        const json& s = out.summary;
        row[mode] = {{"ready_s", s["startup"]["all_agents_ready_s"]},
                     {"wall_time_s", s["wall_time_s"]},
                     {"steps_per_s", lockstep_rate(b.dir() / name)},
                     {"steps", s["steps"]},
                     {"credentials_s", s["security"].value("credentials_s", json(nullptr))},
                     {"rss_mb", s["startup"]["rss_mb_per_agent_median"]},
                     {"process_failures", s["process_failures"].size()}};
      }
      const auto r = [&](const char* key) {
        return row.contains("secure") && row["secure"][key].is_number() && row["plain"][key].is_number()
                   ? ratio(row["secure"][key].get<double>(), row["plain"][key].get<double>())
                   : json(nullptr);
      };
      row["ratio_ready"] = r("ready_s");
      row["ratio_steps_per_s"] = r("steps_per_s");
      st[std::to_string(n)] = row;
    }
    sec["startup"] = st;
    result["secure"] = sec;
  }

  // (d) wall-clock deadline misses.
  if (b.want("wallclock")) {
    json wall = json::object();
    const int n = quick ? 8 : 128;
    for (const double hz : quick ? std::vector<double>{10.0} : std::vector<double>{10.0, 50.0}) {
      if (runtime::stop_requested()) break;
      const int steps = quick ? 30 : static_cast<int>(hz * 10.0);  // 10 s of stepping
      b.say("swarm run: " + std::to_string(n) + " agents, wall clock " + std::to_string(static_cast<int>(hz)) +
            " Hz ...");
      const std::string name = "wallclock-" + std::to_string(n) + "-" + std::to_string(static_cast<int>(hz)) + "hz";
      runtime::DomainLease lease;
      const std::string sc = b.scenario(name, n, "{mode: wallclock, rate_hz: " + std::to_string(hz) + "}", steps, 0.0);
      DeadlineObserver obs(lease.domain(), b.uri_for(n + 3), 1.0 / hz);
      const auto out = b.run(sc, name, lease.domain());
      const DeadlineMisses m = obs.finish();
      const double per10k =
          m.agent_steps ? 1e4 * static_cast<double>(m.misses()) / static_cast<double>(m.agent_steps) : 0.0;
      b.say("raw Cyclone DDS wall clock: 1 world + " + std::to_string(n) + " agent processes at " +
            std::to_string(static_cast<int>(hz)) + " Hz ...");
      const json raw = b.raw_world(n, steps, hz);
      wall[std::to_string(static_cast<int>(hz)) + "hz"] = {
          {"agents", n},
          {"rate_hz", hz},
          {"agent_steps", m.agent_steps},
          {"misses", m.misses()},
          {"misses_per_10k", m.agent_steps ? json(per10k) : json(nullptr)},
          {"late_reply", m.late_reply},
          {"no_reply", m.no_reply},
          {"late_tick", m.late_tick},
          {"agents_seen", m.agents},
          {"ready_s", out.summary["startup"]["all_agents_ready_s"]},
          {"raw_misses_per_10k", raw.value("misses_per_10k", json(nullptr))},
          {"raw_agent_steps", raw.value("agent_steps", json(nullptr))}};
      if (raw.contains("error")) wall[std::to_string(static_cast<int>(hz)) + "hz"]["raw_error"] = raw["error"];
    }
    result["wallclock"] = wall;
  }

  // (i) a wall-clock agent's CPU while the world waits for the rest of the swarm (idle.hpp).
  if (b.want("idle")) {
    b.say("swarm-agent waiting for the world (wall clock, 10 Hz) ...");
    const std::string sc = b.scenario("idle-wait", 2, "{mode: wallclock, rate_hz: 10}", 100000, 0.0);
    result["idle_wait"] = waiting_agent_cpu(b.bin(), b.dir().string(), sc, b.uri_for(3), quick ? 2.0 : 10.0);
  }

  // (f) group formation: coordinator/tools/formation_bench.py (request -> committed).
  if (b.want("formation") && !quick) {
    json form = json::object();
    for (const int n : {48, 128}) {
      if (runtime::stop_requested()) break;
      b.say("group formation: " + std::to_string(n) + " agents (coordinator/tools/formation_bench.py) ...");
      const fs::path out = b.dir() / ("formation-" + std::to_string(n));
      fs::create_directories(out);
      const std::string log = (out / "formation_bench.out").string();
      const std::string cmd = "SWARM_BIN='" + b.bin() + "' python3 '" +
                              runtime::share_path("coordinator/tools/formation_bench.py") + "' " + std::to_string(n) +
                              " 5 '" + out.string() + "' > '" + log + "' 2>&1";
      const int rc = std::system(cmd.c_str());
      const json r = last_json_line(log);
      if (!r.is_object()) {
        form[std::to_string(n)] = {{"error", "formation_bench.py exited with " + std::to_string(rc) + "; see " + log}};
        continue;
      }
      form[std::to_string(n)] = {{"agents", n},
                                 {"request_to_commit_ms", {{"p50", r["latency_ms_p50"]}, {"p99", r["latency_ms_p99"]}}},
                                 {"requests", r["requests"]},
                                 {"results", r["results"]},
                                 {"ready_s", r["all_ready_s"]}};
    }
    result["formation"] = form;
  }
  result["machine"]["load_average_at_end"] = load_average();
  result["wall_time_s"] = since(t_all);
  return result;
}

namespace {
std::string num(const json& v, const char* fmt = "%.3g") {
  if (!v.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v.get<double>());
  return buf;
}
}  // namespace

std::string format_bench(const json& r) {
  std::ostringstream o;
  char line[256];
  const auto row = [&](const std::string& what, const std::string& swarm, const std::string& raw,
                       const std::string& ratio, const std::string& target) {
    std::snprintf(line, sizeof line, "%-44s %-18s %-18s %-8s %s\n", what.c_str(), swarm.c_str(), raw.c_str(),
                  ratio.c_str(), target.c_str());
    o << line;
  };
  o << "swarm bench" << (r.value("quick", false) ? " --quick" : "") << ": " << r["machine"]["cores"]
    << " cores, Cyclone DDS " << r["machine"]["cyclonedds"].get<std::string>() << ", load average "
    << num(r["machine"]["load_average_at_start"], "%.1f") << " -> " << num(r["machine"]["load_average_at_end"], "%.1f")
    << " (figures on a shared machine are noisy)\n\n";
  row("figure", "swarm", "raw DDS", "ratio", "target");
  if (r.contains("roundtrip_us")) {
    const auto& s = r["roundtrip_us"];
    const auto& w = r["raw_roundtrip_us"];
    row("(a) pose->reading round trip median, us", num(s["median"], "%.1f"), num(w["median"], "%.1f"),
        num(r["ratio_median"], "%.2f"), "ratio <= 2");
    row("    p99, us", num(s["p99"], "%.1f"), num(w["p99"], "%.1f"), num(r["ratio_p99"], "%.2f"), "");
    if (r.contains("ddsperf_roundtrip_us"))
      for (const auto& [mode, d] : r["ddsperf_roundtrip_us"].items()) {
        if (d.contains("error")) {
          row("    ddsperf " + mode, d["error"].get<std::string>(), "", "", "");
          continue;
        }
        const bool best = mode == "listener";
        row("    vs ddsperf " + mode + ": median / p99, us", num(s["median"], "%.1f") + " / " + num(s["p99"], "%.1f"),
            num(d["median_us"], "%.1f") + " / " + num(d["p99_us"], "%.1f"),
            best ? num(r.value("ratio_median_ddsperf", json(nullptr)), "%.2f") + " / " +
                       num(r.value("ratio_p99_ddsperf", json(nullptr)), "%.2f")
                 : "",
            best ? "<= 1.5 / <= 2" : "");
      }
  }
  if (r.contains("latency_accuracy"))
    for (const auto& [k, v] : r["latency_accuracy"].items()) {
      // raw: a pong that sleeps the latency before it answers.
      const auto raw_err = [&](const char* q) {
        return num(v.value("raw_abs_error_us", json::object()).value(q, json(nullptr)), "%.0f");
      };
      row("(b) injected " + k + ": |delivered-configured| p50, us", num(v["abs_error_us"]["p50"], "%.0f"),
          raw_err("p50"), "", "");
      row("    p99, us (the world's own lateness p99)",
          num(v["abs_error_us"]["p99"], "%.0f") + " (" + num(v["field_service_timer_error_us"]["p99"], "%.0f") + ")",
          raw_err("p99"), "", "p99 < 300 us");
    }
  if (r.contains("lockstep"))
    for (const auto& [k, v] : r["lockstep"].items())
      row("(c) lock-step steps/s, " + k + " agents", num(v["steps_per_s"], "%.1f"),
          num(v.value("raw_steps_per_s", json(nullptr)), "%.1f"), num(v.value("ratio", json(nullptr)), "%.2f"),
          k == "16" ? ">= 1000" : "");
  if (r.contains("pack"))
    for (const auto& [k, v] : r["pack"].items()) {
      const std::string what = std::to_string(v["agents"].get<int>()) + " agents, " +
                               std::to_string(v["agents_per_process"].get<int>()) + " per process";
      row("(h) pack: ready_s, " + what, num(v["ready_s"], "%.2f"), "", "", v["agents"] == 1000 ? "<= 30 s" : "");
      row("    lock-step steps/s", num(v["steps_per_s"], "%.1f"), "", "", v["agents"] == 1000 ? ">= 5" : "");
      row("    rss_mb per agent (median)", num(v["rss_mb"], "%.2f"), "", "", "");
    }
  if (r.contains("wallclock"))
    for (const auto& [k, v] : r["wallclock"].items())
      row("(d) deadline misses /10k agent-steps, " + std::to_string(v["agents"].get<int>()) + " agents " + k,
          num(v["misses_per_10k"], "%.1f") + " (" + std::to_string(v["agent_steps"].get<std::uint64_t>()) + ")",
          num(v.value("raw_misses_per_10k", json(nullptr)), "%.1f"), "", k == "10hz" ? "0 at 10 Hz" : "");
  if (r.contains("startup"))
    for (const auto& [k, v] : r["startup"].items()) {
      const json raw = v.value("raw", json::object());
      row("(e) start-up ready_s, " + k + " processes", num(v["ready_s"], "%.2f"),
          raw.contains("ready_s") && raw["ready_s"].is_number()
              ? num(raw["ready_s"], "%.2f")
              : "not all in " + num(raw.value("timeout_s", json(0.0)), "%.0f") + " s",
          num(v["ratio_ready"], "%.1f"),
          k == "128"   ? "<= 10 s"
          : k == "200" ? "<= 20 s"
                       : "");
      row("    rss_mb per agent (median)", num(v["rss_mb"], "%.1f"), num(raw.value("rss_mb", json(nullptr)), "%.1f"),
          num(v["ratio_rss"], "%.2f"), "< 12 MB");
    }
  if (r.contains("secure")) {
    // Columns: secure, plain, secure / plain.
    const auto& rt = r["secure"]["roundtrip_us"];
    row("(g) secure: round trip median, us", num(rt["secure"]["median"], "%.1f"),
        num(rt["plain"]["median"], "%.1f") + " plain", num(rt["ratio_median"], "%.2f"), "");
    row("    p99, us", num(rt["secure"]["p99"], "%.1f"), num(rt["plain"]["p99"], "%.1f") + " plain",
        num(rt["ratio_p99"], "%.2f"), "");
    for (const char* mode : {"secure_sign", "secure_none"})
      if (rt.contains(mode))
        row(std::string("    median, us, data ") +
                (std::string(mode) == "secure_sign" ? "signed only" : "not protected"),
            num(rt[mode]["median"], "%.1f"), num(rt["plain"]["median"], "%.1f") + " plain", "", "");
    for (const auto& [k, v] : r["secure"]["startup"].items()) {
      if (!v.contains("secure")) continue;
      row("(g) secure: start-up ready_s, " + k + " agents", num(v["secure"]["ready_s"], "%.2f"),
          num(v["plain"]["ready_s"], "%.2f") + " plain", num(v["ratio_ready"], "%.2f"), "");
      row("    lock-step steps/s", num(v["secure"]["steps_per_s"], "%.1f"),
          num(v["plain"]["steps_per_s"], "%.1f") + " plain", num(v["ratio_steps_per_s"], "%.2f"), "");
      row("    credentials made in, s", num(v["secure"]["credentials_s"], "%.3f"), "", "", "");
    }
  }
  if (r.contains("idle_wait")) {
    const auto& v = r["idle_wait"];
    row("(i) wall-clock agent idle, waiting, CPU-s/s",
        v.contains("error")
            ? v["error"].get<std::string>()
            : num(v["cpu_per_s"], "%.4f") + " (" + num(v["cpu_s"], "%.2f") + " in " + num(v["wall_s"], "%.0f") + " s)",
        "", "", "< 0.075");
  }
  if (r.contains("formation"))
    for (const auto& [k, v] : r["formation"].items()) {
      if (v.contains("error")) {
        row("(f) group formation, " + k + " agents", "error", "n/a", "", v["error"].get<std::string>());
        continue;
      }
      row("(f) request->commit p50 / p99 ms, " + k + " agents",
          num(v["request_to_commit_ms"]["p50"], "%.0f") + " / " + num(v["request_to_commit_ms"]["p99"], "%.0f"), "n/a",
          "", "");
    }
  o << "\nruns and logs: " << r["bench_dir"].get<std::string>() << " (" << num(r["wall_time_s"], "%.0f") << " s)\n";
  return o.str();
}

}  // namespace swarm::bench
