// swarm-agent: one agent of the swarm, its own process. Parses its flags and runs an AgentShell
// (swarm_agent_shell): the agent's pure driver and logic wired to DDS, with its embedded
// group-formation service (docs/ARCHITECTURE.md, "One path"; docs/GROUP_FORMATION.md "Over DDS").
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "swarm/agent/agent_pack.hpp"
#include "swarm/agent/agent_shell.hpp"
#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

using namespace swarm;

int main(int argc, char** argv) {
  CLI::App app{
      "swarm-agent: one agent of a swarm, its own process. Publishes its pose and measurements over\n"
      "DDS, receives its readings from the field service, and runs the scenario's strategy. Started by\n"
      "`swarm run`; run it yourself (one per container, machine or robot) with the same scenario file.\n"
      "With --ids, one process runs several agents on one DDS participant (pack mode, as `swarm run\n"
      "--agents-per-process K` starts it), each with its own identity, endpoints, log and report.",
      "swarm-agent"};
  std::string scenario_path;
  unsigned id = 0;
  std::vector<unsigned> ids;
  std::uint32_t incarnation = 0;
  std::optional<int> agents;
  std::optional<std::uint64_t> seed;
  double world_timeout = 10.0;
  std::string request_help;
  std::vector<double> start_at;
  runtime::ProcessFlags flags;
  CLI::Option_group* which = app.add_option_group("agent", "which agent(s) this process runs: exactly one of");
  which->add_option("--id", id, "this agent's id, 0..agents-1");
  which
      ->add_option("--ids", ids,
                   "I,J,...: run these agents in this one process (pack mode; their scripted requests for "
                   "help come from the scenario's `script:`)")
      ->delimiter(',');
  which->require_option(1);
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--agents", agents, "number of agents (overrides the scenario)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed (overrides the scenario)");
  app.add_option("--incarnation", incarnation, "restart count of this agent (fault runs)")->capture_default_str();
  app.add_option(
         "--world-timeout", world_timeout,
         "seconds without the field service's clock before giving up, from the world's first step on (before it: this or 90 s, whichever is longer, for the start-up of a large swarm)")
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
    const scenario::Scenario sc = scenario::load_scenario(scenario_path, agents, seed);
    if (!ids.empty()) {
      if (!request_help.empty() || !start_at.empty())
        throw std::invalid_argument("--request-help and --start-at are for one agent (--id), not a pack (--ids)");
      agent::PackOptions po;
      for (unsigned i : ids) {
        if (static_cast<int>(i) >= sc.agents.count)
          throw std::invalid_argument("--ids: agent " + std::to_string(i) + " is not one of the run's " +
                                      std::to_string(sc.agents.count) + " agents");
        if (std::find(po.ids.begin(), po.ids.end(), i) != po.ids.end())
          throw std::invalid_argument("--ids: agent " + std::to_string(i) + " is listed twice");
        po.ids.push_back(i);
      }
      for (const auto& h : sc.script) po.scripted[h.agent] = groups::ScriptedRequest{h.step, h.n_min};
      po.incarnation = incarnation;
      po.run_dir = flags.run_dir;
      po.world_timeout_s = world_timeout;
      po.log_level = flags.log_level;
      const std::string name = "pack-" + std::to_string(ids.front());
      const std::string uri = runtime::apply_process_flags(flags);
      log = runtime::setup_logging({name, flags.run_dir + "/" + name + ".log", flags.log_level, true});
      log->info("swarm-agent pid {}: a pack of {} agents, scenario {} (DDS config {})", ::getpid(), ids.size(),
                sc.source_path, uri);
      return agent::run_pack(sc, po, log);
    }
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
