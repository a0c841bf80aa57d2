// `swarm run --dry-run` and the run's progress texts: what a run would start, and how it reads
// while it starts and once it has ended.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "injector.hpp"
#include "swarm/agent/from_scenario.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::launcher {

scenario::Scenario load_run_scenario(const RunOptions& opts, const std::string& path) {
  std::vector<std::string> sets = opts.sets;
  if (opts.agents_per_process) {
    if (*opts.agents_per_process < 1 || *opts.agents_per_process > scenario::kMaxAgentsPerProcess)
      throw scenario::ScenarioError("swarm run", 0, "--agents-per-process",
                                    "must be in [1, " + std::to_string(scenario::kMaxAgentsPerProcess) + "], got " +
                                        std::to_string(*opts.agents_per_process));
    sets.push_back("agents.per_process=" + std::to_string(*opts.agents_per_process));
  }
  scenario::Scenario sc = scenario::load_scenario(path, opts.agents, opts.seed, sets);
  if (sc.agents.per_process <= 1) return sc;
  const std::string key = opts.agents_per_process ? "--agents-per-process" : "agents.per_process";
  const std::string where = opts.agents_per_process ? "swarm run" : path;
  const auto refuse = [&](const std::string& why) { throw scenario::ScenarioError(where, 0, key, why); };
  if (opts.secure || sc.security == scenario::Security::secure)
    refuse("pack mode needs plain mode: secure mode gives each process one identity and its permissions");
  if (opts.isolation == "netns")
    refuse("pack mode cannot be combined with --isolation netns (a namespace per process)");
  if (opts.isolation == "container")
    refuse("pack mode cannot be combined with --isolation container (a container per process)");
  if (!opts.agent_args.empty()) refuse("--agent-arg needs one process per agent");
  for (std::size_t i = 0; i < sc.faults.size(); ++i)
    if (const std::string why = pack_mode_refusal(sc.faults[i], true); !why.empty())
      throw scenario::ScenarioError(path, 0, "faults[" + std::to_string(i) + "]", why);
  return sc;
}

std::vector<std::vector<int>> agent_packs(const scenario::Scenario& sc) {
  std::vector<std::vector<int>> packs;
  const auto k = static_cast<std::size_t>(std::max(1, sc.agents.per_process));
  for (int i = 0; i < sc.agents.count; ++i) {
    if (sc.agents.is_external(i)) continue;
    if (packs.empty() || packs.back().size() >= k) packs.emplace_back();
    packs.back().push_back(i);
  }
  return packs;
}

RunPlan plan_run(const RunOptions& opts) {
  RunPlan p;
  p.scenario_path = scenario::resolve_scenario(opts.scenario, runtime::share_path("scenarios"));
  const scenario::Scenario sc = load_run_scenario(opts, p.scenario_path);
  for (int id = 0; id < sc.agents.count; ++id)  // what the agents would refuse
    (void)agent::config_from_scenario(sc, static_cast<msg::AgentId>(id));
  if (!opts.dds_config && scenario::agent_processes(sc.agents.count, sc.agents.per_process) > kMaxAgentsPerDomain)
    throw scenario::ScenarioError(
        opts.agents ? "--agents" : p.scenario_path, 0, opts.agents ? "" : "agents.count",
        std::to_string(sc.agents.count) + " agents do not fit in one DDS domain: the shipped config has room for " +
            std::to_string(kDomainParticipants) +
            " participants per domain, and a run also has the field service, "
            "the recorder and the launcher's observer, so at most " +
            std::to_string(kMaxAgentsPerDomain) + " agents (a larger run needs a config of your own: --dds-config)");
  p.name = sc.name;
  p.seed = sc.seed;
  p.agents = sc.agents.count;
  p.strategy = to_string(sc.strategy.type);
  p.field = field::to_string(sc.world.field.kind);
  p.max_steps = sc.stop.max_steps;
  p.domain = opts.domain ? std::to_string(*opts.domain)
                         : "a free one of 1.." + std::to_string(runtime::kMaxDomain) + ", leased at the start";
  p.run_dir = opts.out_dir.empty() ? "runs/" + sc.name + "-<date>-<time>-s" + std::to_string(sc.seed) : opts.out_dir;
  p.processes = {"recorder", "field_service"};
  p.agents_per_process = sc.agents.per_process;
  for (const auto& pack : agent_packs(sc))  // (not external agents)
    p.processes.push_back((p.agents_per_process > 1 ? "pack-" : "agent-") + std::to_string(pack.front()));
  p.isolation = opts.isolation;
  p.security = opts.secure || sc.security == scenario::Security::secure ? "secure" : "plain";
  p.naming = sc.dds.naming == scenario::DdsNaming::ros2 ? "ros2" : "swarm";
  if (p.security == "secure" && p.naming == "ros2")
    throw scenario::ScenarioError(p.scenario_path, 0, "dds.naming",
                                  "ros2 naming needs plain mode (no --secure): the run's "
                                  "signed permissions name swarm's topics");
  return p;
}

nlohmann::json plan_json(const RunPlan& p) {
  return {{"dry_run", true},        {"scenario", p.name},       {"scenario_path", p.scenario_path},
          {"seed", p.seed},         {"agents", p.agents},       {"strategy", p.strategy},
          {"field", p.field},       {"max_steps", p.max_steps}, {"dds_domain", p.domain},
          {"run_dir", p.run_dir},   {"processes", p.processes}, {"isolation", p.isolation},
          {"security", p.security}, {"dds_naming", p.naming},   {"agents_per_process", p.agents_per_process}};
}

std::string format_plan(const RunPlan& p) {
  std::ostringstream o;
  o << "swarm run --dry-run: " << p.name << " (" << p.scenario_path << ") is valid; nothing was started\n"
    << "  agents:     " << p.agents << " (" << p.strategy << " on a " << p.field << " field), seed " << p.seed
    << ", at most " << p.max_steps << " steps\n"
    << "  processes:  " << p.processes.size() << ": recorder, field_service";
  if (p.agents_per_process > 1 && p.processes.size() > 2)
    o << ", " << p.processes[2] << (p.processes.size() > 3 ? " .. " + p.processes.back() : "") << " ("
      << p.agents_per_process << " agents each, on one DDS participant)";
  else if (p.agents > 0)
    o << ", agent-0" << (p.agents > 1 ? " .. agent-" + std::to_string(p.agents - 1) : "");
  // External agents (agents.external) are the agents missing from the processes.
  std::string external;
  for (int i = 0; i < p.agents && p.agents_per_process == 1; ++i)
    if (std::find(p.processes.begin(), p.processes.end(), "agent-" + std::to_string(i)) == p.processes.end())
      external += (external.empty() ? "" : ", ") + std::to_string(i);
  if (!external.empty()) o << " but the external agent(s) " << external;
  o << " (and the launcher's DDS observer)\n"
    << "  DDS domain: " << p.domain << "\n"
    << "  isolation:  " << p.isolation << "\n"
    << "  security:   " << p.security
    << (p.security == "secure" ? " (credentials in RUN/security; docs/SECURITY.md)" : "") << "\n"
    << "  DDS naming: " << p.naming
    << (p.naming == "ros2" ? " (topics rt/swarm/..., types swarm_msgs::msg::dds_::*_, standard mirrors)" : "") << "\n"
    << "  run folder: " << p.run_dir << "\n";
  return o.str();
}

std::string startup_progress(std::size_t discovered, std::size_t total, double seconds) {
  char buf[160];
  int len = std::snprintf(buf, sizeof buf, "starting agents: %zu/%zu discovered, %.1f s", discovered, total, seconds);
  if (discovered > 0 && discovered < total) {
    // At the pace so far (waves are discovered one after another).
    const double left = seconds / static_cast<double>(discovered) * static_cast<double>(total - discovered);
    std::snprintf(buf + len, sizeof buf - static_cast<std::size_t>(len), ", about %.0f s left", left);
  }
  return buf;
}

std::string final_agents_text(const AgentEnds& e, std::size_t total) {
  std::string s = "agents " + std::to_string(e.finished) + "/" + std::to_string(total) + " finished";
  if (e.failed > 0) s += ", " + std::to_string(e.failed) + " failed";
  if (e.stopped > 0) s += ", " + std::to_string(e.stopped) + " stopped";
  const std::size_t never = total - std::min(total, e.finished + e.failed + e.stopped);
  if (never > 0) s += ", " + std::to_string(never) + " never started";
  return s;
}

}  // namespace swarm::launcher
