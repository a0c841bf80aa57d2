// (d) wall-clock deadline misses of `swarm run`, beside raw DDS.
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

void wallclock_bench(const Bench& b, json& result) {
  const bool quick = b.opts().quick;
  // (d) wall-clock deadline misses.
  if (b.want("wallclock")) {
    json wall = json::object();
    const int n = quick ? 8 : 128;
    for (const double hz : {10.0, 50.0}) {
      if (runtime::stop_requested()) break;
      const int steps = static_cast<int>(hz * (quick ? 3.0 : 10.0));  // 3 s (quick) or 10 s of stepping
      b.say("swarm run: " + std::to_string(n) + " agents, wall clock " + std::to_string(static_cast<int>(hz)) +
            " Hz ...");
      const std::string name = "wallclock-" + std::to_string(n) + "-" + std::to_string(static_cast<int>(hz)) + "hz";
      runtime::DomainLease lease;
      // (`start: met`: the ticks are counted once the start-up is over, as the lock-step runs'
      // steps are; a start-up of 128 processes that outlasted the stepping decided this figure.)
      const std::string sc =
          b.scenario(name, n, "{mode: wallclock, start: met, rate_hz: " + std::to_string(hz) + "}", steps, 0.0);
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
}

}  // namespace swarm::bench
