#pragma once
// The scenario's `faults:` and `script:` lists (docs/SCENARIOS.md, "Faults"; docs/FAULTS.md).
// Private to swarm_scenario.
#include "swarm/scenario/scenario.hpp"
#include "yaml_reader.hpp"

namespace swarm::scenario::detail {
// Reads top's `faults` and `script` (if present) into s; s.agents.count must be set.
void parse_faults_section(const MapReader& top, Scenario& s);
}  // namespace swarm::scenario::detail
