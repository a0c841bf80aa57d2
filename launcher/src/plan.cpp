// `swarm run --dry-run` and the run's progress texts: what a run would start, and how it reads
// while it starts and once it has ended.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include <spdlog/fmt/fmt.h>

#include "injector.hpp"
#include "launch_plan.hpp"
#include "swarm/agent/from_scenario.hpp"
#include "swarm/faults/fault.hpp"
#include "swarm/launcher/preflight.hpp"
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

namespace {

// What an isolated run cannot do, refused before anything starts (podman's availability is the
// environment's to check).
void check_isolation(const RunOptions& opts, const scenario::Scenario& sc, const std::string& path) {
  if (opts.isolation != "none" && opts.isolation != "netns" && opts.isolation != "container")
    throw scenario::ScenarioError("swarm run", 0, "--isolation",
                                  "must be none, netns or container, not '" + opts.isolation + "'");
  if (opts.isolation != "none" && opts.dds_config)
    throw scenario::ScenarioError("swarm run", 0, "--isolation",
                                  opts.isolation + " generates every process's DDS config; drop --dds-config");
  if (opts.isolation != "container") return;
  // The run's network is internal: nothing outside it reaches the processes.
  if (!sc.agents.external.empty())
    throw scenario::ScenarioError(
        path, 0, "agents.external",
        "external agents cannot reach a container run's internal network: run without --isolation container");
  if (sc.observers.count > 0)
    throw scenario::ScenarioError(
        path, 0, "observers.count",
        "outside observers cannot reach a container run's internal network: run without --isolation container");
}

// External agents (agents.external): their programs are not ours to start, and need ids the run
// has (after --agents) and the plain wire (they hold no credentials of the run's CA). ROS 2 naming
// needs the plain wire too.
void check_wire(const scenario::Scenario& sc, const std::string& path, bool secure, dds::Naming naming) {
  const int n = sc.agents.count;
  for (const int id : sc.agents.external)
    if (id >= n)
      throw scenario::ScenarioError(
          path, 0, "agents.external",
          "agent " + std::to_string(id) + " is not one of the run's " + std::to_string(n) + " agents");
  if (secure && !sc.agents.external.empty())
    throw scenario::ScenarioError(path, 0, "agents.external", "external agents need plain mode (no --secure)");
  if (secure && naming == dds::Naming::ros2)
    throw scenario::ScenarioError(path, 0, "dds.naming",
                                  "ros2 naming needs plain mode (no --secure): the run's signed "
                                  "permissions name swarm's topics");
}

// Faults (scenario `faults:`, live `swarm fault`): each process watches RUN_DIR/faults/NAME.json.
void check_faults(const scenario::Scenario& sc, const std::string& path, const std::string& isolation) {
  const int n = sc.agents.count;
  for (std::size_t i = 0; i < sc.faults.size(); ++i)
    if (const auto e = faults::validate(sc.faults[i], n))
      throw scenario::ScenarioError(path, 0, "faults[" + std::to_string(i) + "]" + (e->key.empty() ? "" : "." + e->key),
                                    e->message);
    else if (sc.faults[i].layer == "network" && isolation == "none")
      throw scenario::ScenarioError(
          path, 0, "faults[" + std::to_string(i) + "].layer",
          "a network-layer fault drops packets in the processes' network namespaces: run with --isolation "
          "netns or --isolation container");
}

// Start the agents in waves: each wave is discovered (its poses seen by the launcher) before the
// next starts. Starting dozens of DDS participants at once on 2 cores makes discovery traffic
// (every announcement to every participant index) and CPU contention grow together; waves keep
// each discovery round small. Pack mode: waves of `wave` pack processes.
std::vector<Wave> agent_waves(const LaunchPlan& p, const RunOptions& opts) {
  const scenario::Scenario& sc = p.sc;
  const int wave = std::max(1, opts.launch_wave);
  std::vector<Wave> waves;
  for (std::size_t first = 0; p.per_process > 1 && first < p.packs.size(); first += static_cast<std::size_t>(wave)) {
    const std::size_t last = std::min(p.packs.size(), first + static_cast<std::size_t>(wave));
    Wave w;
    for (std::size_t k = first; k < last; ++k) {
      std::string ids;
      for (const int i : p.packs[k]) ids += (ids.empty() ? "" : ",") + std::to_string(i);
      w.processes.push_back({"pack-" + std::to_string(p.packs[k].front()), "swarm-agent", {"--ids", ids}, {}, false});
    }
    w.below = p.packs[last - 1].back() + 1;
    w.timeout_s = 10 + 2 * p.per_process;
    waves.push_back(std::move(w));
  }
  for (int first = 0; p.per_process == 1 && first < p.agents; first += wave) {
    Wave w;
    w.below = std::min(p.agents, first + wave);
    for (int i = first; i < w.below; ++i) {
      if (sc.agents.is_external(i)) continue;
      ProcessSpec a{"agent-" + std::to_string(i), "swarm-agent", {"--id", std::to_string(i)}, {}, true};
      for (const auto& [who, arg] : opts.agent_args)
        if (who == i) a.tail.push_back(arg);
      for (const auto& h : sc.script)  // scenario `script:` requests for help
        if (h.agent == static_cast<msg::AgentId>(i))
          a.tail.push_back("--request-help=" + std::to_string(h.step) + ":" + std::to_string(h.n_min));
      w.processes.push_back(std::move(a));
    }
    waves.push_back(std::move(w));
  }
  for (Wave& w : waves) w.expected = p.started_below(w.below);
  return waves;
}

}  // namespace

std::size_t LaunchPlan::pack_size(const std::string& name) const {
  const auto it = pack_sizes.find(name);
  return it == pack_sizes.end() ? 0 : it->second;
}

int LaunchPlan::started_below(int last) const {
  int c = 0;
  for (int i = 0; i < last; ++i) c += sc.agents.is_external(i) ? 0 : 1;
  return c;
}

LaunchPlan plan_launch(const RunOptions& opts, scenario::Scenario sc, std::string path) {
  check_isolation(opts, sc, path);
  LaunchPlan p;
  p.sc = std::move(sc);
  p.path = std::move(path);
  p.command_line = "swarm run " + opts.scenario;
  p.agents = p.sc.agents.count;
  p.per_process = p.sc.agents.per_process;
  p.packs = agent_packs(p.sc);
  p.agent_processes = p.per_process > 1 ? static_cast<int>(p.packs.size()) : p.agents;
  for (const auto& k : p.packs)
    if (p.per_process > 1) {
      const std::string name = "pack-" + std::to_string(k.front());
      p.pack_sizes[name] = k.size();
      for (const int i : k) p.pack_of["agent-" + std::to_string(i)] = name;
    }
  p.started_agents = p.started_below(p.agents);
  p.isolation = opts.isolation;
  p.secure = opts.secure || p.sc.security == scenario::Security::secure;
  // ROS 2 naming (`dds: {naming: ros2}`, swarm run --ros2): every process, the launcher's observer
  // among them, names topics and types as ROS 2 does (dds::Naming).
  p.naming = p.sc.dds.naming == scenario::DdsNaming::ros2 ? dds::Naming::ros2 : dds::Naming::swarm;
  check_wire(p.sc, p.path, p.secure, p.naming);
  check_faults(p.sc, p.path, p.isolation);
  if (p.secure) {
    p.credential_processes = {"field_service", "recorder", "launcher"};
    for (int i = 0; i < p.agents; ++i) p.credential_processes.push_back("agent-" + std::to_string(i));
  }
  // agents, field service, recorder, launcher, and the outside observers the world waits for
  p.participants = p.agent_processes + 3 + p.sc.observers.count;
  p.estimated_bytes = estimated_run_bytes(p.agents, p.sc.stop.max_steps);
  p.recorder = {"recorder", "swarm-recorder", {"--command-line", p.command_line}, {}, false};
  p.field_service = {
      "field_service", "swarm-field-service", {"--start-timeout", std::to_string(opts.start_timeout_s)}, {}, true};
  p.waves = agent_waves(p, opts);
  return p;
}

std::vector<std::string> common_args(const LaunchPlan& p, const std::string& scenario_copy, const std::string& run_dir,
                                     const std::string& log_level, int domain) {
  std::vector<std::string> argv = {"--scenario",  scenario_copy,
                                   "--agents",    std::to_string(p.agents),
                                   "--seed",      std::to_string(p.sc.seed),
                                   "--run-dir",   run_dir,
                                   "--log-level", log_level,
                                   "--domain",    std::to_string(domain)};
  if (p.secure) argv.insert(argv.end(), {"--security", "secure"});
  if (p.naming == dds::Naming::ros2) argv.insert(argv.end(), {"--dds-naming", "ros2"});
  return argv;
}

ProcessSpec restart_spec(const LaunchPlan& p, const RunOptions& opts, const std::string& name,
                         std::uint32_t incarnation, const std::optional<Vec3>& start_at) {
  if (name == "recorder") return p.recorder;  // reopens run.db and appends
  const std::string id = name.substr(name.find('-') + 1);
  ProcessSpec c{name, "swarm-agent", {"--id", id, "--incarnation", std::to_string(incarnation)}, {}, true};
  if (start_at)
    c.tail.push_back(fmt::format("--start-at={:.17g},{:.17g},{:.17g}", start_at->x(), start_at->y(), start_at->z()));
  for (const auto& [who, arg] : opts.agent_args)
    if (std::to_string(who) == id) c.tail.push_back(arg);
  return c;
}

LaunchPlan checked_plan(const RunOptions& opts) {
  const std::string path = scenario::resolve_scenario(opts.scenario, runtime::share_path("scenarios"));
  scenario::Scenario sc = load_run_scenario(opts, path);
  for (int id = 0; id < sc.agents.count; ++id)  // what the agents would refuse
    (void)agent::config_from_scenario(sc, static_cast<msg::AgentId>(id));
  if (!opts.dds_config && scenario::agent_processes(sc.agents.count, sc.agents.per_process) > kMaxAgentsPerDomain)
    throw scenario::ScenarioError(
        opts.agents ? "--agents" : path, 0, opts.agents ? "" : "agents.count",
        std::to_string(sc.agents.count) + " agents do not fit in one DDS domain: the shipped config has room for " +
            std::to_string(kDomainParticipants) +
            " participants per domain, and a run also has the field service, "
            "the recorder and the launcher's observer, so at most " +
            std::to_string(kMaxAgentsPerDomain) + " agents (a larger run needs a config of your own: --dds-config)");
  return plan_launch(opts, std::move(sc), path);
}

RunPlan plan_run(const RunOptions& opts) {
  const LaunchPlan lp = checked_plan(opts);
  const scenario::Scenario& sc = lp.sc;
  RunPlan p;
  p.scenario_path = lp.path;
  p.name = sc.name;
  p.seed = sc.seed;
  p.agents = lp.agents;
  p.strategy = to_string(sc.strategy.type);
  p.field = field::to_string(sc.world.field.kind);
  p.max_steps = sc.stop.max_steps;
  p.domain = opts.domain ? std::to_string(*opts.domain)
                         : "a free one of 1.." + std::to_string(runtime::kMaxDomain) + ", leased at the start";
  p.run_dir = opts.out_dir.empty() ? "runs/" + sc.name + "-<date>-<time>-s" + std::to_string(sc.seed) : opts.out_dir;
  p.processes = {lp.recorder.name, lp.field_service.name};
  for (const Wave& w : lp.waves)  // (not external agents)
    for (const ProcessSpec& s : w.processes) p.processes.push_back(s.name);
  p.agents_per_process = lp.per_process;
  p.isolation = lp.isolation;
  p.security = lp.secure ? "secure" : "plain";
  p.naming = lp.naming == dds::Naming::ros2 ? "ros2" : "swarm";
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
