#pragma once
// What `swarm run` starts, decided before anything starts: a pure function of the options and
// the loaded scenario (no files, no processes, no clock). run.cpp turns it into a run:
// environment.hpp sets up the domain, the configs and the namespaces or containers,
// supervision.hpp starts and watches the processes, summary.hpp judges what they did.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/types.hpp"
#include "swarm/dds/entity.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::launcher {

// One process the launcher starts: RUN_BIN/program, then `args`, then the arguments every
// process gets (common_args), then `--faults RUN_DIR/faults/NAME.json` if fault_file, then `tail`.
struct ProcessSpec {
  std::string name;     // "recorder", "field_service", "agent-3", "pack-16"
  std::string program;  // "swarm-agent", ...
  std::vector<std::string> args, tail;
  bool fault_file = true;  // (not the recorder, not a pack: a pack's agents have their own)
};

// Agents started at once; the next wave starts once the launcher has seen a pose of every
// started agent below `below` (external agents come when they come), or after timeout_s.
struct Wave {
  std::vector<ProcessSpec> processes;
  int below = 0;
  int expected = 0;  // started agents below `below`
  int timeout_s = 10;
};

struct LaunchPlan {
  scenario::Scenario sc;
  std::string path;          // the scenario's file
  std::string command_line;  // the recorder's --command-line: "swarm run SCENARIO"
  int agents = 0;
  // Pack mode (agents.per_process K > 1): one process per pack of K agents, "pack-FIRST".
  int per_process = 1;
  std::vector<std::vector<int>> packs;
  int agent_processes = 0;
  std::map<std::string, std::size_t> pack_sizes;  // "pack-16" -> its agents (pack mode)
  std::map<std::string, std::string> pack_of;     // "agent-17" -> "pack-16" (pack mode)
  int started_agents = 0;                         // agents the run starts (not external ones)
  std::string isolation;                          // "none", "netns" or "container"
  bool secure = false;
  dds::Naming naming = dds::Naming::swarm;
  std::vector<std::string> credential_processes;  // secure mode: an identity each
  int participants = 0;                           // in the run's domain (the shipped config's sizing)
  std::uint64_t estimated_bytes = 0;              // of the run folder (preflight.hpp)
  ProcessSpec recorder, field_service;
  std::vector<Wave> waves;  // the agent processes, in start order

  // The agents of the process `name` (a pack's; 0 for anything else).
  std::size_t pack_size(const std::string& name) const;
  // Agents the run starts with an id below `last`.
  int started_below(int last) const;
};

// Throws scenario::ScenarioError for a bad --isolation (or one combined with --dds-config) and for
// what the run cannot do: external agents outside the run, in secure mode or in a container run;
// outside observers in a container run; ros2 naming in secure mode; a fault that does not
// validate, or a network-layer fault without --isolation. Whether this machine can isolate (root,
// podman and the image) is checked by the environment, not here.
LaunchPlan plan_launch(const RunOptions& opts, scenario::Scenario sc, std::string path);

// The one plan of `swarm run`, `swarm run --dry-run` and `swarm validate` (plan_run): opts.scenario
// found and loaded with the run's overrides (load_run_scenario), what every agent would refuse
// (agent::config_from_scenario), the room in a DDS domain, then plan_launch. Each refusal is a
// scenario::ScenarioError, thrown before the run has a folder, a domain or credentials.
LaunchPlan checked_plan(const RunOptions& opts);

// The arguments every process gets, after its own.
std::vector<std::string> common_args(const LaunchPlan& plan, const std::string& scenario_copy,
                                     const std::string& run_dir, const std::string& log_level, int domain);

// An agent process started again by a fault (name "agent-ID"): a restarted process, not a new
// robot, so it resumes at its last pose if the launcher saw one; a restarted agent of a pack runs
// in a process of its own. Its --agent-arg arguments follow (not the scenario's scripted requests).
ProcessSpec restart_spec(const LaunchPlan& plan, const RunOptions& opts, const std::string& name,
                         std::uint32_t incarnation, const std::optional<Vec3>& start_at);

}  // namespace swarm::launcher
