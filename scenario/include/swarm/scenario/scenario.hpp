#pragma once
// Scenario files (YAML): what world to simulate, how many agents start where, which strategy
// they run, the clock, and when the run stops. Format: docs/SCENARIOS.md.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarm/core/types.hpp"
#include "swarm/field/world.hpp"

namespace swarm::scenario {

struct AgentsSpec {
  int count = 3;
  std::vector<Vec3> positions;  // explicit starts, or
  Vec3 region_min = Vec3::Zero();  // a start region (a box; z = 0 for 2D fields)
  Vec3 region_max = Vec3::Zero();
  double max_step = 0.5;  // maximum step length per step
  std::string motion = "single_integrator";  // or "unicycle"
  double max_turn_rate = 0.0;  // rad/step, unicycle only; 0 = unlimited
};

struct GradientParams {
  double step = 0.5;           // delta_1, eq. (49)
  double perturbation = 0.01;  // std of delta, eq. (52)
};

// One struct per strategy type; later issues add types (and their parameter structs) here.
struct StrategySpec {
  std::string type = "gradient";
  GradientParams gradient;
};

struct ClockSpec {
  bool lockstep = true;
  double dt = 0.1;               // s per step
  double rate_hz = 10;           // wall-clock mode
  double step_timeout_s = 5;     // lock-step: a silent agent is declared dead after this
};

struct StopSpec {
  std::uint64_t max_steps = 500;
  std::optional<double> value_tolerance;     // |z(r) - z_min| < eta
  std::optional<double> distance_tolerance;  // distance to nearest source
  bool require_all = false;                  // any agent (false) or every agent (true)
};

struct Scenario {
  std::string name, description, source_path, text;
  std::uint64_t seed = 1;
  field::WorldSpec world;
  AgentsSpec agents;
  StrategySpec strategy;
  ClockSpec clock;
  StopSpec stop;
  std::string on_agent_exit = "continue";  // or "abort"
};

// A rejected scenario. what() = "FILE:LINE: KEY: MESSAGE" (line 1-based; ":LINE" left out when
// line == 0, "KEY: " left out when key is empty).
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string message_;
};

// Parse and validate; throws ScenarioError. `source_name` names the text in errors and becomes
// source_path; `name` defaults to source_name's stem.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name);
// Read and parse a file; throws ScenarioError (also when the file cannot be read).
Scenario load_scenario_file(const std::string& path);

// Start positions of `count` agents: the first `count` explicit positions (ScenarioError if
// there are fewer), else uniform in the region, deterministic from the scenario's seed (agent
// i's start depends only on (seed, i)).
std::vector<Vec3> start_positions(const Scenario& s, int count);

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

}  // namespace swarm::scenario
