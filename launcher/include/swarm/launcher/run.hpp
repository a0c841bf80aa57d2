#pragma once
// `swarm run`: start a field service and N agents for a scenario, watch them, show progress,
// stop cleanly, and summarise.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarm::launcher {

struct RunOptions {
  std::string scenario;                 // a path or a shipped scenario's name
  std::optional<int> agents;            // overrides the scenario's count
  std::optional<std::uint64_t> seed;    // overrides the scenario's seed
  std::string out_dir;                  // run folder (default: runs/<name>-<time>-s<seed>)
  bool json = false;                    // stdout: exactly one JSON object
  bool quiet = false;                   // no progress, children's stderr to files
  std::optional<std::string> dds_config;
  std::optional<int> domain;            // DDS domain (default: a free one, leased for the run)
  std::string log_level = "info";
  double start_timeout_s = 60.0;
  int launch_wave = 8;                  // agents started at once (see run.cpp)
  // Extra arguments for one agent's process (--agent-arg ID:ARG), e.g. {3, "--request-help=20:3"}.
  std::vector<std::pair<int, std::string>> agent_args;
  // "none": every process in the host's network namespace, DDS on loopback (the default).
  // "netns": every process (and the launcher's observer) in a network namespace of its own,
  // joined by a bridge, each with a generated Cyclone config (isolation/, docs/DEPLOYMENT.md).
  std::string isolation = "none";
};

struct RunOutcome {
  int exit_code = 0;        // 0 converged, 1 not converged (or aborted), 2 bad input, 130 interrupted
  nlohmann::json summary;   // the `--json` object (also written to RUN_DIR/summary.json)
};

// Runs a scenario to the end. Throws scenario::ScenarioError on a bad scenario (before anything
// starts) and std::runtime_error on a launcher failure (after stopping every child).
RunOutcome run_scenario(const RunOptions& opts);

// Prints the human-readable summary of a run.
std::string format_summary(const nlohmann::json& summary);

}  // namespace swarm::launcher
