// swarm-agent: one agent of the swarm, its own process. Parses its flags and runs an AgentShell
// (swarm_agent_shell): the agent's pure driver and logic wired to DDS, with its embedded
// group-formation service (docs/ARCHITECTURE.md, "One path"; docs/GROUP_FORMATION.md "Over DDS").
#include <unistd.h>

#include <cmath>
#include <optional>
#include <stdexcept>

#include "swarm/agent/agent_shell.hpp"
#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/process.hpp"

using namespace swarm;

int main(int argc, char** argv) {
  CLI::App app{
      "swarm-agent: one agent of a swarm, its own process. Publishes its pose and measurements over\n"
      "DDS, receives its readings from the field service, and runs the scenario's strategy. Started by\n"
      "`swarm run`; run it yourself (one per container, machine or robot) with the same scenario file.",
      "swarm-agent"};
  std::string scenario_path;
  unsigned id = 0;
  std::uint32_t incarnation = 0;
  std::optional<int> agents;
  std::optional<std::uint64_t> seed;
  double world_timeout = 10.0;
  std::string request_help;
  std::vector<double> start_at;
  runtime::ProcessFlags flags;
  app.add_option("--id", id, "this agent's id, 0..agents-1")->required();
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--agents", agents, "number of agents (overrides the scenario)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed (overrides the scenario)");
  app.add_option("--incarnation", incarnation, "restart count of this agent (fault runs)")->capture_default_str();
  app.add_option("--world-timeout", world_timeout, "seconds without the field service's clock before giving up, from the world's first step on (before it: this or 90 s, whichever is longer, for the start-up of a large swarm)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--request-help", request_help,
                 "STEP:NMIN: ask for a group of NMIN agents at step STEP (scripted trigger for tests and fault runs)")
      ->check(groups::check_scripted_request);
  app.add_option("--start-at", start_at,
                 "X,Y[,Z]: start here instead of the scenario's start (a restarted agent resumes where it was)")
      ->delimiter(',')
      ->expected(2, 3);
  runtime::add_process_flags(app, flags);
  return runtime::run_process(app, argc, argv, [&](std::shared_ptr<spdlog::logger>& log) {
    const scenario::Scenario sc = runtime::load_scenario(scenario_path, agents, seed);
    const std::string name = "agent-" + std::to_string(id);
    const std::string uri = runtime::apply_process_flags(flags);
    log = runtime::setup_logging({name, flags.run_dir + "/" + name + ".log", flags.log_level, true});
    log->info("swarm-agent pid {} scenario {} (DDS config {})", ::getpid(), sc.source_path, uri);
    std::optional<groups::ScriptedRequest> scripted;
    if (!request_help.empty()) scripted = groups::parse_scripted_request(request_help);
    std::optional<Vec3> at;
    if (!start_at.empty()) {
      for (double v : start_at)
        if (!std::isfinite(v)) throw std::invalid_argument("--start-at: coordinates must be finite numbers");
      at = Vec3(start_at[0], start_at[1], start_at.size() > 2 ? start_at[2] : 0.0);
    }
    agent::AgentShell shell(sc, {id, incarnation, flags.run_dir, world_timeout, scripted, at}, log);
    return shell.run();
  });
}
