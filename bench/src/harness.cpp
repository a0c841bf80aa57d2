#include "harness.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "stats.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::bench {
namespace fs = std::filesystem;
using nlohmann::json;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

json read_json(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return nullptr;
  json j = json::parse(f, nullptr, false);
  return j.is_discarded() ? json(nullptr) : j;
}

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

// The last line of a file that parses as a JSON object (a tool's result line).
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

// Steps per second of a lock-step run: the field service's steps over the time from its first
// step (after every start-up gate: agents present, the recorder, observers) to its stop, as its
// report states them (field_service.report.json "stepping"). The raw side times the same span.
json lockstep_rate(const fs::path& run_dir) {
  std::ifstream f(run_dir / "field_service.report.json");
  const json rep = json::parse(f, nullptr, false);
  if (!rep.is_object() || !rep.contains("stepping") || !rep["stepping"].is_object()) return nullptr;
  const json& st = rep["stepping"];
  const double steps = st.value("steps", 0.0), dt = st.value("stop_s", 0.0) - st.value("first_step_s", 0.0);
  return steps > 0 && dt > 0 ? json(steps / dt) : json(nullptr);
}

json startup_of(const json& summary) {
  const json& st = summary["startup"];
  return {{"ready_s", st["all_agents_ready_s"]},
          {"rss_mb", st["rss_mb_per_agent_median"]},
          {"rss_mb_max", st["rss_mb_per_agent_max"]},
          {"process_failures", summary["process_failures"].size()}};
}

Bench::Bench(const BenchOptions& o) : opts_(o) {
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

std::string Bench::scenario(const std::string& name, int agents, const std::string& clock, int max_steps,
                            double latency_ms, int per_process) const {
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
    << "agents: {count: " << agents << ", region: {min: [0, 0], max: [" << side << ", " << side << "]}, max_step: 0.01"
    << (per_process > 1 ? ", per_process: " + std::to_string(per_process) : std::string()) << "}\n"
    << "strategy: {type: gradient, step: 0.001, perturbation: 0.0001}\n"
    << "clock: " << clock << "\n"
    << "stop: {max_steps: " << max_steps << ", distance_tolerance: 0.0001}\n"
    << "on_agent_exit: continue\n";
  return p.string();
}

launcher::ChildSpec Bench::child(const std::string& name, std::vector<std::string> argv, int processes) const {
  launcher::ChildSpec c;
  c.name = name;
  c.argv = std::move(argv);
  c.stdout_path = (dir_ / (name + ".out")).string();
  c.stderr_path = (dir_ / (name + ".err")).string();
  c.env = {"CYCLONEDDS_URI=" + uri_for(processes)};
  return c;
}

launcher::RunOutcome Bench::run(const std::string& scenario_path, const std::string& name, std::optional<int> domain,
                                bool secure, double start_timeout_s) const {
  launcher::RunOptions o;
  o.secure = secure;
  o.scenario = scenario_path;
  o.out_dir = (dir_ / name).string();
  fs::remove_all(o.out_dir);
  o.json = true;
  o.quiet = true;
  o.start_timeout_s = start_timeout_s;
  o.domain = domain;
  // (`swarm run` sizes the shipped config itself when CYCLONEDDS_URI is not set.)
  return launcher::run_scenario(o);
}

}  // namespace swarm::bench
