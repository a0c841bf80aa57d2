// Scenario files: reading one (with a process's overrides), the shipped ones, and finding one by
// name. Private to swarm_scenario.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sections.hpp"
#include "swarm/scenario/scenario.hpp"
#include "yaml_reader.hpp"

namespace swarm::scenario {

namespace fs = std::filesystem;

Scenario load_scenario_file(const std::string& path, const std::vector<Override>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, "", "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path, overrides);
}

Scenario load_scenario(const std::string& path, std::optional<int> agents, std::optional<std::uint64_t> seed,
                       const std::vector<std::string>& sets, Deployment where) {
  std::vector<Override> overrides;
  for (const auto& text : sets) overrides.push_back(parse_override(text));
  Scenario s = load_scenario_file(path, overrides);
  if (agents && where == Deployment::InProcess) {
    if (*agents < 1 || *agents > kMaxInProcessAgents)
      throw ScenarioError(
          path, 0, "--agents",
          "must be in [1, " + std::to_string(kMaxInProcessAgents) + "] in process, got " + std::to_string(*agents));
    s.agents.count = *agents;
  } else if (agents && s.agents.per_process > 1) {
    // Pack mode: the domain bounds the processes (the scenario's agents.per_process, or swarm
    // run --agents-per-process, which the launcher's copy of the scenario holds).
    if (*agents < 1 || *agents > detail::max_run_agents(s.agents.per_process))
      throw ScenarioError(path, 0, "--agents",
                          detail::packed_agents_limit(s.agents.per_process) + ", got " + std::to_string(*agents));
    s.agents.count = *agents;
  } else if (agents) {
    if (*agents < 1 || *agents > kMaxAgents)
      throw ScenarioError(path, 0, "--agents",
                          "must be in [1, " + std::to_string(kMaxAgents) + "] (" +
                              std::to_string(kMaxParticipantsPerDomain) + " DDS participants per domain), got " +
                              std::to_string(*agents));
    s.agents.count = *agents;
  }
  if (seed) s.seed = *seed;
  (void)start_positions(s, s.agents.count);  // explicit positions: enough of them?
  return s;
}

std::vector<ShippedScenario> list_scenarios(const std::string& dir) {
  std::vector<ShippedScenario> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    ShippedScenario sc;
    sc.name = e.path().stem().string();
    sc.path = e.path().string();
    try {
      const YAML::Node n = YAML::LoadFile(sc.path);
      if (n.IsMap() && n["description"] && n["description"].IsScalar()) {
        const std::string d = n["description"].Scalar();
        sc.description = d.substr(0, d.find('\n'));
      }
    } catch (const std::exception& ex) {
      sc.description = std::string("(unreadable: ") + ex.what() + ")";
    }
    out.push_back(std::move(sc));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

std::string resolve_scenario(const std::string& name_or_path, const std::string& dir) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  std::vector<std::string> tried = {name_or_path};
  const bool plain_name = name_or_path.find('/') == std::string::npos;
  if (plain_name && !name_or_path.empty()) {
    const std::string file = fs::path(name_or_path).extension() == ".yaml" ? name_or_path : name_or_path + ".yaml";
    const std::string candidate = (fs::path(dir) / file).string();
    if (fs::is_regular_file(candidate, ec)) return candidate;
    tried.push_back(candidate);
  }
  std::vector<std::string> names;
  for (const auto& s : list_scenarios(dir)) names.push_back(s.name);
  std::string msg = "no such scenario (tried: " + detail::join(tried) + ")";
  const std::string near = detail::nearest(name_or_path, names);
  if (!near.empty()) msg += "; did you mean '" + near + "'?";
  msg += names.empty() ? "; no scenarios in " + dir : "; shipped: " + detail::join(names);
  throw ScenarioError(name_or_path, 0, "", msg);
}

}  // namespace swarm::scenario
