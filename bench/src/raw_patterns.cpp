// The raw side of every comparison of `swarm bench`: the same patterns in plain Cyclone DDS
// (swarm-bench-raw: ping-pong, mesh, world and agents) and Cyclone's own ddsperf.
#include "harness.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <thread>

#include "stats.hpp"
#include "swarm/bench/ddsperf.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::bench {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const char* receive_word(Bench::Receive rx) { return rx == Bench::Receive::listener ? "listener" : "waitset"; }
}  // namespace

json Bench::raw_pingpong(int count, double delay_ms, Receive rx) const {
  runtime::DomainLease lease;
  const std::string d = std::to_string(lease.domain());
  launcher::Supervisor sup;
  const std::string delay = std::to_string(delay_ms);
  // Each pattern keeps its own logs: raw-ping.out, raw-ping-5ms.out, raw-ping-waitset.out, ...
  const std::string tag = (delay_ms > 0.0 ? "-" + std::to_string(static_cast<int>(delay_ms)) + "ms" : "") +
                          (rx == Receive::waitset ? "-waitset" : "");
  sup.start(
      child("raw-pong" + tag,
            {bin_ + "/swarm-bench-raw", "pong", "--domain", d, "--delay-ms", delay, "--receive", receive_word(rx)}, 2));
  const std::string out = (dir_ / ("raw-ping" + tag + ".out")).string();
  fs::remove(out);
  std::vector<std::string> ping = {bin_ + "/swarm-bench-raw", "ping",       "--domain", d,           "--count",
                                   std::to_string(count),     "--delay-ms", delay,      "--receive", receive_word(rx)};
  if (delay_ms > 0.0) ping.insert(ping.end(), {"--warmup", "10"});
  sup.start(child("raw-ping" + tag, ping, 2));
  wait_for_child(sup, "raw-ping" + tag, std::chrono::seconds(120));
  sup.stop_all(std::chrono::milliseconds(2000));
  json r = last_json_line(out);
  if (!r.is_object())
    throw std::runtime_error("raw DDS ping-pong gave no result (see " + out + " and raw-ping" + tag + ".err)");
  return r;
}

json Bench::ddsperf_pingpong(double seconds, const std::string& mode) const {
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

json Bench::raw_mesh(int n, double timeout_s) const {
  runtime::DomainLease lease;
  const std::string d = std::to_string(lease.domain());
  const fs::path mdir = dir_ / ("raw-mesh-" + std::to_string(n));
  fs::create_directories(mdir);
  for (const auto& e : fs::directory_iterator(mdir)) fs::remove(e.path());
  launcher::Supervisor sup;
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    launcher::ChildSpec c = child("raw-mesh",
                                  {bin_ + "/swarm-bench-raw", "mesh", "--domain", d, "--n", std::to_string(n), "--id",
                                   std::to_string(i), "--ready-file", (mdir / (std::to_string(i) + ".ready")).string()},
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

json Bench::raw_world(int n, int steps, double rate_hz, Receive rx) const {
  runtime::DomainLease lease;
  const std::string d = std::to_string(lease.domain());
  const std::string tag = "raw-world-" + std::to_string(n) +
                          (rate_hz > 0 ? "-" + std::to_string(static_cast<int>(rate_hz)) + "hz" : "") +
                          (rx == Receive::waitset ? "-waitset" : "");
  launcher::Supervisor sup;
  for (int i = 0; i < n; ++i) {
    launcher::ChildSpec c = child(
        tag + "-agent",
        {bin_ + "/swarm-bench-raw", "agent", "--domain", d, "--id", std::to_string(i), "--receive", receive_word(rx)},
        n + 1);
    c.name = tag + "-agent-" + std::to_string(i);
    c.stdout_path = c.stderr_path = (dir_ / (tag + "-agents.log")).string();
    sup.start(c);
  }
  const std::string out = (dir_ / (tag + ".out")).string();
  fs::remove(out);
  std::vector<std::string> argv = {
      bin_ + "/swarm-bench-raw", "world",     "--domain",      d, "--n", std::to_string(n), "--count",
      std::to_string(steps),     "--receive", receive_word(rx)};
  if (rate_hz > 0) argv.insert(argv.end(), {"--rate-hz", std::to_string(rate_hz)});
  sup.start(child(tag, argv, n + 1));
  wait_for_child(sup, tag, std::chrono::seconds(300));
  sup.stop_all(std::chrono::milliseconds(3000));
  const json r = last_json_line(out);
  return r.is_object() ? r
                       : json{{"error", "swarm-bench-raw world gave no result (see " + out + " and " + tag + ".err)"}};
}

}  // namespace swarm::bench
