#pragma once
// The sections of a scenario file, one reader each, by the file's format (docs/SCENARIOS.md):
// world_section.cpp (field, noise, latency), run_sections.cpp (agents, clock, stop, observers),
// strategy_section.cpp (strategy), faults_section.cpp (faults, script); document.cpp holds the
// document itself and its --set overrides, scenario.cpp puts the sections together. Private to
// swarm_scenario.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "swarm/scenario/scenario.hpp"
#include "yaml_reader.hpp"

namespace swarm::scenario::detail {

field::FieldSpec parse_field(const MapReader& m);
field::NoiseSpec parse_noise(const MapReader& m, int dims);
field::LatencySpec parse_latency(const MapReader& m);

AgentsSpec parse_agents(const MapReader& m, int dims);
// The most agents a run can have with `per_process` agents to a process: kMaxAgents processes of
// them, and at most kMaxPackedAgents agents when packed.
constexpr int max_run_agents(int per_process) {
  if (per_process <= 1) return kMaxAgents;
  return kMaxAgents * per_process < kMaxPackedAgents ? kMaxAgents * per_process : kMaxPackedAgents;
}
// Pack mode's limit on the agents (max_run_agents), in words: "at most 494 agents with
// agents.per_process 2 (247 processes of 2 agents: a DDS domain holds 250 participants)".
std::string packed_agents_limit(int per_process);
ClockSpec parse_clock(const MapReader& m);
StopSpec parse_stop(const MapReader& m);
ObserversSpec parse_observers(const MapReader& m);

StrategySpec parse_strategy(const MapReader& m);
// What the strategy `s` (read from `st`) needs of the agents and the field's dimension.
void check_strategy(const MapReader& st, const StrategySpec& s, const AgentsSpec& agents, int dims);

// Where each of the first `max` documents of `text` starts and where its root node is. Throws
// YAML::ParserException like YAML::Load.
struct DocumentMarks {
  YAML::Mark start, root;
};
std::vector<DocumentMarks> read_documents(const std::string& text, int max);
// Sets o.path in `root` to o.value (see Override).
void apply_override(YAML::Node& root, const Override& o);

}  // namespace swarm::scenario::detail
