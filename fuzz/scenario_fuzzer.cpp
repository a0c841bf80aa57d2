// libFuzzer target: the scenario loader (scenario::parse_scenario) on any text, optionally with
// one `--set` override (an input whose first line is "#--set KEY.PATH=VALUE" passes the rest of
// that line as the override; to YAML the line is a comment).
//
// What must hold for every input (docs/SECURITY.md, "Fuzzing"):
// * the loader returns a Scenario or throws ScenarioError, nothing else (no other exception, no
//   crash, no leak, no undefined behaviour, no hang);
// * an accepted scenario is one the run can execute: its values are inside the ranges of
//   scenario.hpp, its text (what the run's processes read) is accepted again with the same
//   values, every agent gets a finite start position and the world answers each start with a
//   finite reading and a latency inside its range.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "swarm/field/world.hpp"
#include "swarm/scenario/scenario.hpp"

namespace {

using namespace swarm;

[[noreturn]] void broken(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "scenario fuzzer: invariant broken: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}
void require(bool ok, const char* what, const std::string& detail = {}) {
  if (!ok) broken(what, detail);
}
bool finite(const Vec3& v) { return v.allFinite(); }

void check_accepted(const scenario::Scenario& s) {
  using namespace swarm::scenario;
  // Pack mode (agents.per_process > 1) takes up to kMaxPackedAgents agents, in at most kMaxAgents
  // processes; one process per agent, up to kMaxAgents.
  require(s.agents.count >= 1 && s.agents.count <= (s.agents.per_process > 1 ? kMaxPackedAgents : kMaxAgents) &&
              agent_processes(s.agents.count, std::max(1, s.agents.per_process)) <= kMaxAgents,
          "agents.count in [1, kMaxAgents], or kMaxPackedAgents in at most kMaxAgents packs",
          std::to_string(s.agents.count) + " agents, per_process " + std::to_string(s.agents.per_process));
  require(std::isfinite(s.clock.dt) && s.clock.dt > 0 && s.clock.dt <= kMaxDt, "clock.dt in (0, kMaxDt]");
  require(s.clock.rate_hz >= kMinRateHz && s.clock.rate_hz <= kMaxRateHz, "clock.rate_hz in range");
  require(s.clock.step_timeout_s >= kMinStepTimeoutS && s.clock.step_timeout_s <= kMaxStepTimeoutS,
          "clock.step_timeout_s in range");
  require(s.stop.max_steps >= 1 && s.stop.max_steps <= kMaxSteps, "stop.max_steps in [1, kMaxSteps]");
  require(std::isfinite(s.agents.max_step) && s.agents.max_step >= 0, "agents.max_step finite");

  // What the run's processes read is the scenario text: it must load to the same scenario.
  Scenario again;
  try {
    again = parse_scenario(s.text, s.source_path);
  } catch (const ScenarioError& e) {
    broken("Scenario::text is accepted again", e.what());
  }
  require(again.seed == s.seed && again.agents.count == s.agents.count && again.stop.max_steps == s.stop.max_steps &&
              again.strategy.type == s.strategy.type && again.faults.size() == s.faults.size(),
          "Scenario::text loads to the same scenario");

  const std::vector<Vec3> starts = start_positions(s, s.agents.count);
  require(starts.size() == static_cast<std::size_t>(s.agents.count), "one start per agent");
  const field::World world(s.world, s.seed);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    require(finite(starts[i]), "finite start position", "agent " + std::to_string(i));
    msg::Pose pose;
    pose.agent_id = static_cast<msg::AgentId>(i);
    pose.position = starts[i];
    const field::Answer a = world.answer(pose, 0.0);
    require(std::isfinite(a.reading.value), "finite reading at the start", "agent " + std::to_string(i));
    require(std::isfinite(a.delay_ms) && a.delay_ms >= 0 && a.delay_ms <= kMaxLatencyMs,
            "latency in [0, kMaxLatencyMs]", std::to_string(a.delay_ms));
    for (const double b : a.reading.bearings) require(std::isfinite(b), "finite bearing");
    require(std::isfinite(world.distance_to_source(starts[i])), "finite distance to the source");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<scenario::Override> overrides;
  static const std::string kSet = "#--set ";
  if (text.rfind(kSet, 0) == 0) {
    const std::size_t eol = text.find('\n');
    const std::string line = text.substr(kSet.size(), eol == std::string::npos ? std::string::npos : eol - kSet.size());
    try {
      overrides.push_back(scenario::parse_override(line));
    } catch (const scenario::ScenarioError&) {
      return 0;  // not KEY=VALUE: refused, as it must be
    }
  }
  scenario::Scenario s;
  try {
    s = scenario::parse_scenario(text, "fuzz.yaml", overrides);
  } catch (const scenario::ScenarioError& e) {
    // A rejection names what is wrong.
    require(e.what() != nullptr && *e.what() != '\0' && !e.errors().empty(), "a rejection says why");
    return 0;
  }
  check_accepted(s);
  return 0;
}
