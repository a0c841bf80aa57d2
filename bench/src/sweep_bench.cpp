// (j) in-process sweeps at scale: `swarm sweep`'s path (the processes' own drivers and protocol on
// the in-memory bus) with thousands of agents in one episode, timed as a user's sweep is.
#include <chrono>
#include <string>
#include <vector>

#include "harness.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/sweep/sweep.hpp"

namespace swarm::bench {
using nlohmann::json;

namespace {

struct SweepCase {
  std::string name;      // the key under result["sweep"]
  std::string scenario;  // a file
  int agents;
  int max_steps;
  int seeds;
};

// One sweep of `c` in process, on every core: its speed and what its episodes did.
json sweep_case(const Bench& b, const SweepCase& c) {
  b.say("swarm sweep (in process): " + c.name + ", " + std::to_string(c.agents) + " agents, " +
        std::to_string(c.seeds) + " episode(s) of at most " + std::to_string(c.max_steps) + " steps ...");
  const std::vector<std::string> sets = {"stop.max_steps=" + std::to_string(c.max_steps)};
  const scenario::Scenario sc =
      scenario::load_scenario(c.scenario, c.agents, std::nullopt, sets, scenario::Deployment::InProcess);
  sweep::SweepRequest r;
  r.path = c.scenario;
  r.seeds = static_cast<std::uint64_t>(c.seeds);
  r.agents = c.agents;
  r.sets = sets;
  const auto t0 = Clock::now();
  const sweep::SweepResult res = sweep::run_sweep(sc, r);
  const double wall = since(t0);
  double steps = 0.0;
  for (const auto& e : res.list) steps += e.value("steps", 0.0);
  const double episodes = static_cast<double>(res.list.size());
  return {{"scenario", sc.name},
          {"agents", c.agents},
          {"max_steps", c.max_steps},
          {"episodes", res.list.size()},
          {"failed", res.failed},
          {"interrupted", res.interrupted},
          {"wall_s", wall},
          {"episodes_per_min", wall > 0.0 ? 60.0 * episodes / wall : 0.0},
          {"mean_steps", episodes > 0.0 ? steps / episodes : 0.0},
          {"agent_steps_per_s", wall > 0.0 ? steps * c.agents / wall : 0.0},
          {"jobs", res.summary.value("jobs", 0)}};
}

}  // namespace

void sweep_bench(const Bench& b, json& result) {
  if (!b.want("sweep")) return;
  const bool quick = b.opts().quick;
  const int n = quick ? 1000 : 10000;
  std::vector<SweepCase> cases;
  // The lock-step scenario of (c) (gradient agents: no group protocol), written for 200 agents
  // (a DDS run's limit) and swept at n, as `swarm sweep FILE --agents N` does; two episodes (one
  // per core).
  cases.push_back({"gradient", b.scenario("sweep-gradient", 200, "{mode: lockstep}", 100, 0.0), n, 100, 2});
  // A shipped scenario where groups form and dissolve all the time (switching, strategy.groups:
  // many), at 240 and (full) 1,000 agents in its own region. Every agent takes every peer's pose
  // each step and keeps its last 8 (the strategy uses them), in process as over DDS: time and
  // memory grow as N^2, which is what the two sizes show (1 GB at 1,000 agents; 10,000 would need
  // about 100 GB).
  cases.push_back({"many_groups_240", runtime::share_path("scenarios/many-groups-24.yaml"), 240, quick ? 30 : 100, 1});
  if (!quick) cases.push_back({"many_groups_1000", runtime::share_path("scenarios/many-groups-24.yaml"), 1000, 50, 1});
  json out = json::object();
  for (const SweepCase& c : cases) {
    if (runtime::stop_requested()) break;
    try {
      out[c.name] = sweep_case(b, c);
    } catch (const std::exception& e) {
      out[c.name] = {{"error", e.what()}};
    }
  }
  result["sweep"] = out;
}

}  // namespace swarm::bench
