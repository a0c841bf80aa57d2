// `swarm run` in lock-step: (c) steps per second beside raw DDS, (e) start-up and RSS of the same
// runs beside raw DDS, and (h) pack mode.
#include "harness.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <thread>

#include "stats.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::bench {
namespace fs = std::filesystem;
using nlohmann::json;

json lockstep_bench(const Bench& b, json& result) {
  const bool quick = b.opts().quick;
  // (c) lock-step steps per second, and (e) start-up and RSS, from the same runs.
  json lockstep = json::object(), startup = json::object();
  if (b.want("lockstep") || b.want("startup")) {
    std::vector<std::pair<int, int>> runs;  // agents, steps
    if (quick)
      runs = {{3, 1000}, {16, 300}};
    else {
      if (b.want("lockstep")) runs = {{3, 3000}, {16, 1000}, {64, 300}, {128, 100}};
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
      const auto out = b.run(b.scenario(name, n, Bench::kLockstepClock, steps, 0.0), name, std::nullopt);
      const json& s = out.summary;
      const std::string key = std::to_string(n);
      if (b.want("lockstep") && n != 200) {
        const json rate = lockstep_rate(b.dir() / name);
        b.say("raw Cyclone DDS lock-step: 1 world + " + key + " agent processes ...");
        const json raw = b.raw_world(n, quick ? 300 : 1000, 0.0);
        b.say("raw Cyclone DDS lock-step from wait sets: 1 world + " + key + " agent processes ...");
        const json raw_ws = b.raw_world(n, quick ? 300 : 1000, 0.0, Bench::Receive::waitset);
        lockstep[key] = {{"agents", n},
                         {"steps", s["steps"]},
                         {"steps_per_s", rate},
                         {"raw_steps_per_s", raw.value("steps_per_s", json(nullptr))},
                         {"ratio", rate.is_number() && raw.value("steps_per_s", json(nullptr)).is_number()
                                       ? ratio(rate.get<double>(), raw["steps_per_s"].get<double>())
                                       : json(nullptr)},
                         {"raw_waitset_steps_per_s", raw_ws.value("steps_per_s", json(nullptr))},
                         {"reason", s["reason"]},
                         {"load_average_before", load0}};
        if (raw.contains("error")) lockstep[key]["raw_error"] = raw["error"];
        if (raw_ws.contains("error")) lockstep[key]["raw_waitset_error"] = raw_ws["error"];
      }
      if (b.want("startup") && n != 3) startup[key] = startup_of(s);
    }
  }
  if (!lockstep.empty()) result["lockstep"] = lockstep;
  return startup;
}

void pack_bench(const Bench& b, json& result) {
  const bool quick = b.opts().quick;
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
      const auto out =
          b.run(b.scenario(name, p.agents, Bench::kLockstepClock, p.steps, 0.0, p.per_process), name, std::nullopt);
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
}

void startup_bench(const Bench& b, json startup, json& result) {
  // Raw DDS start-up beside (e): the same "everyone sees everyone's sample" pattern.
  if (!startup.empty()) {
    for (auto& [key, v] : startup.items()) {
      if (runtime::stop_requested()) break;
      const int n = std::stoi(key);
      b.say("raw Cyclone DDS: " + key + " processes, each matching every other's sample ...");
      // (60 s also in --quick: a mesh of 16 is ready in about a second, but on a loaded CI machine
      // a tighter bound would turn the slowness into a missing figure.)
      const json r = b.raw_mesh(n, 60.0);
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
}

}  // namespace swarm::bench
