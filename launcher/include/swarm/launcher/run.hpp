#pragma once
// `swarm run`: start a field service and N agents for a scenario, watch them, show progress,
// stop cleanly, and summarise.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarm::scenario {
struct Scenario;
}

namespace swarm::launcher {

struct RunOptions {
  std::string scenario;               // a path or a shipped scenario's name
  std::optional<int> agents;          // overrides the scenario's count
  std::optional<std::uint64_t> seed;  // overrides the scenario's seed
  std::vector<std::string> sets;      // `--set KEY.PATH=VALUE` overrides (scenario::Override)
  std::string out_dir;                // run folder (default: runs/<name>-<time>-s<seed>)
  bool json = false;                  // stdout: exactly one JSON object
  bool quiet = false;                 // no progress, children's stderr to files
  std::optional<std::string> dds_config;
  std::optional<int> domain;  // DDS domain (default: a free one, leased for the run)
  std::string log_level = "info";
  double start_timeout_s = 60.0;
  int launch_wave = 8;  // agents started at once (see plan.cpp, agent_waves)
  // Extra arguments for one agent's process (--agent-arg ID:ARG), e.g. {3, "--request-help=20:3"}.
  std::vector<std::pair<int, std::string>> agent_args;
  // "none": every process in the host's network namespace, DDS on loopback (the default).
  // "netns": every process (and the launcher's observer) in a network namespace of its own,
  // joined by a bridge, each with a generated Cyclone config (isolation/, docs/DEPLOYMENT.md).
  // "container": every process (and the observer) in a podman container of its own on an internal
  // podman network made for the run, from `image` (deploy/podman/build-image.sh).
  std::string isolation = "none";
  std::string image = "localhost/swarm:latest";
  // --secure: DDS Security with credentials made for this run in RUN_DIR/security (as the
  // scenario's `security: secure`; docs/SECURITY.md, "Secure mode").
  bool secure = false;
  // --agents-per-process K (pack mode; the scenario's `agents.per_process`): K agents in each
  // agent process, on one DDS participant (agent_pack.hpp, docs/ARCHITECTURE.md "Pack mode").
  std::optional<int> agents_per_process;
};

struct RunOutcome {
  int exit_code = 0;       // 0 converged, 1 not converged (or aborted), 2 bad input, 130 interrupted
  nlohmann::json summary;  // the `--json` object (also written to RUN_DIR/summary.json)
};

// Runs a scenario to the end. Throws scenario::ScenarioError on a bad scenario (before anything
// starts) and std::runtime_error on a launcher failure (after stopping every child).
RunOutcome run_scenario(const RunOptions& opts);

// Prints the human-readable summary of a run. Agents without a pose or a report (an interrupted
// start) are one line per kind, not a row each.
std::string format_summary(const nlohmann::json& summary);

// The shipped DDS config (deploy/cyclonedds.xml) has room for 250 participants per domain
// (MaxAutoParticipantIndex); a run takes one per agent, the field service, the recorder and the
// launcher's observer. With --dds-config the user's config decides.
inline constexpr int kDomainParticipants = 250;
inline constexpr int kMaxAgentsPerDomain = kDomainParticipants - 3;

// What `swarm run` would start, checked before anything starts, by the same plan as the run's
// (launch_plan.hpp, checked_plan): the scenario (with --set, --agents, --seed), what the agents
// would refuse, the room in a DDS domain, and what the run cannot do with its flags (a fault that
// does not validate, a network-layer fault without --isolation, external agents it cannot have,
// pack mode where it cannot work). Throws scenario::ScenarioError. `swarm run --dry-run` prints
// it; `swarm validate` checks a scenario with it.
struct RunPlan {
  std::string scenario_path;
  std::string name;
  std::uint64_t seed = 0;
  int agents = 0;
  std::string strategy, field;
  std::uint64_t max_steps = 0;
  std::string domain;                  // "7", or how a free one is chosen
  std::string run_dir;                 // --out, or the pattern of the default
  std::vector<std::string> processes;  // in start order
  std::string isolation;
  std::string security;        // "plain", or "secure" (--secure or the scenario's `security:`)
  std::string naming;          // "swarm", or "ros2" (--ros2 or the scenario's `dds: {naming: ros2}`)
  int agents_per_process = 1;  // pack mode when > 1
};

// The run's scenario: opts.scenario with --set, --agents-per-process (as the override
// agents.per_process, so that the run's copy of the scenario holds it), --agents and --seed.
// Pack mode (agents.per_process > 1) is refused with a ScenarioError where it cannot work: secure
// mode (one identity per participant), --isolation netns (a namespace per process), --agent-arg,
// and the faults it cannot aim at one agent (pack_mode_refusal).
scenario::Scenario load_run_scenario(const RunOptions& opts, const std::string& path);
// The agent processes of a run: the ids of each (one each, or pack mode's K), external agents
// left out.
std::vector<std::vector<int>> agent_packs(const scenario::Scenario& sc);
RunPlan plan_run(const RunOptions& opts);
nlohmann::json plan_json(const RunPlan& plan);
std::string format_plan(const RunPlan& plan);

// The live progress's texts (contained here so that tests can read them).
// Start-up: "starting agents: 12/48 discovered, 3.1 s, about 9 s left" (no estimate before the
// first agent is discovered).
std::string startup_progress(std::size_t discovered, std::size_t total, double seconds);
// The agents' part of the last progress line, from how their processes ended: "agents: 3/3
// finished", "agents: 2/3 finished, 1 failed", "agents: 0/3 finished, 3 stopped".
struct AgentEnds {
  std::size_t finished = 0, failed = 0, stopped = 0;  // exit 0; exit != 0 or a signal; stopped by us
};
std::string final_agents_text(const AgentEnds& ends, std::size_t total);

}  // namespace swarm::launcher
