#pragma once
// Scenario files (YAML) -> a validated scenario::Scenario (the types: swarm/config/scenario.hpp).
// swarm_scenario is the only code that knows YAML; every kind is turned into its enum here, once,
// and a bad value is an error naming the file, the line, the key and the allowed values.
// Format: docs/SCENARIOS.md.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/config/scenario.hpp"

namespace swarm::scenario {

// `--set KEY.PATH=VALUE` (e.g. "stop.max_steps=50", "faults[0].step=20", "agents.region.min=[0, 0]"):
// VALUE, read as YAML, replaces or adds the key at the dotted path (list elements as key[i],
// missing mappings are created) before the scenario is checked, so that a bad value is reported
// under its key. Throws ScenarioError("--set", ...) when the text is not KEY=VALUE.
struct Override {
  std::string path;   // "stop.max_steps"
  std::string value;  // "50"
};
Override parse_override(const std::string& text);

// Parse and validate; throws ScenarioError with every error of the text. `source_name` names the
// text in errors and becomes source_path; `name` defaults to source_name's stem. With overrides,
// Scenario::text is the overridden document (what the run's processes read).
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        const std::vector<Override>& overrides = {});
// Read and parse a file; throws ScenarioError (also when the file cannot be read).
Scenario load_scenario_file(const std::string& path, const std::vector<Override>& overrides = {});

// What a process's main loads: the file with the command line's overrides (`--set KEY=VALUE`
// texts, then --agents, --seed), its explicit start positions checked for the agents. --agents is
// bounded by where it runs (Deployment). Throws ScenarioError.
Scenario load_scenario(const std::string& path, std::optional<int> agents, std::optional<std::uint64_t> seed,
                       const std::vector<std::string>& sets = {}, Deployment where = Deployment::Processes);

struct ShippedScenario {
  std::string name;
  std::string path;
  std::string description;  // first line of the file's description
};
// *.yaml in dir, sorted by name (empty if dir does not exist).
std::vector<ShippedScenario> list_scenarios(const std::string& dir);
// `name_or_path` if it is an existing file, else dir/NAME.yaml (or dir/NAME if NAME ends in
// .yaml); throws ScenarioError naming what was tried and the shipped names.
std::string resolve_scenario(const std::string& name_or_path, const std::string& dir);

// The Levenshtein distance between two words (the "did you mean" of unknown keys and flags).
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace swarm::scenario
