#include <algorithm>
#include <charconv>

#include "commands.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::cli {

std::vector<std::string> ScenarioFlags::all() const {
  std::vector<std::string> out = sets;
  if (max_steps > 0) out.push_back("stop.max_steps=" + std::to_string(max_steps));
  return out;
}

CLI::Validator whole_number(std::uint64_t min, std::uint64_t max) {
  return CLI::Validator(
      [min, max](std::string& v) {
        std::uint64_t x = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        if (v.empty() || ec != std::errc() || end != v.data() + v.size() || x < min || x > max)
          return "must be a whole number from " + std::to_string(min) + " to " + std::to_string(max) + ", got " +
                 (v.empty() ? "nothing" : v);
        return std::string();
      },
      std::to_string(min) + ".." + std::to_string(max));
}

void add_scenario_flags(CLI::App& cmd, ScenarioFlags& flags) {
  cmd.add_option("--set", flags.sets,
                 "KEY.PATH=VALUE: override any scenario key before the scenario is checked (repeatable), e.g.\n"
                 "--set stop.max_steps=50 --set noise.sigma=0.2 --set faults[0].step=20 (docs/SCENARIOS.md)")
      ->allow_extra_args(false);
  cmd.add_option("--max-steps", flags.max_steps, "stop after N steps (the same as --set stop.max_steps=N)")
      ->check(whole_number(1, 100000000));
}

void add_run_check_flags(CLI::App& cmd, launcher::RunOptions& opts, RunCheckFlags& flags) {
  cmd.add_option("--agents", opts.agents,
                 "number of agents (overrides the scenario); at most " + std::to_string(launcher::kMaxAgentsPerDomain) +
                     " with the shipped DDS config, or that many processes of --agents-per-process agents (at most " +
                     std::to_string(scenario::kMaxPackedAgents) + ")")
      ->check(whole_number(1, 100000));
  cmd.add_option(
         "--agents-per-process", opts.agents_per_process,
         "pack mode: K agents in each agent process, on one DDS participant, each with its own identity, "
         "endpoints, log and report, so that the rest of the run sees the same topics, partitions and ids "
         "(overrides the scenario's agents.per_process; default 1, a process per agent). A kill or pause of one "
         "agent stops only its logic; kill-process kills its whole pack. Not with --secure, --isolation netns or container, "
         "--agent-arg, or transport and skew faults")
      ->check(whole_number(1, scenario::kMaxAgentsPerProcess));
  cmd.add_option("--dds-config", opts.dds_config,
                 "Cyclone DDS XML config for every process (default: $CYCLONEDDS_URI, else the shipped "
                 "loopback-only deploy/cyclonedds.xml)");
  cmd.add_option("--observers", flags.observers,
                 "the world's first step waits (up to observers.timeout_s, 30 s) until N DDS readers from outside\n"
                 "the run read its poses (as --set observers.count=N; docs/INTEROP.md)")
      ->check(whole_number(0, scenario::kMaxObservers));
  cmd.add_flag("--ros2", flags.ros2,
               "ROS 2 naming: topics rt/swarm/... (ROS 2's /swarm/pose, ...), types swarm_msgs::msg::dds_::Pose_ ...\n"
               "(package ros2/swarm_msgs), XCDR1, the same QoS, and standard mirrors (geometry_msgs/PoseStamped on\n"
               "/swarm/agent_<id>/pose, ...) that ROS 2 tools show without a swarm package (as --set dds.naming=ros2;\n"
               "docs/INTEROP.md, \"ROS 2\")");
  cmd.add_flag("--secure", opts.secure,
               "DDS Security: a CA, one identity and signed permissions per process made in RUN/security (0600);\n"
               "each agent may write only its own samples, only the field service the clock and readings, and\n"
               "outsiders without credentials match nothing (as the scenario's `security: secure`; docs/SECURITY.md)");
  cmd.add_option("--isolation", opts.isolation,
                 "none: every process on this machine's loopback (default). netns: every process (agents, field\n"
                 "service, recorder, and the launcher's observer) in a network namespace of its own, joined by a\n"
                 "bridge in a namespace of its own, with a generated DDS config each; needs root. container: every\n"
                 "process in a podman container of its own (--image) on an internal podman network made for the\n"
                 "run; needs root and podman. Everything is removed at the end, on Ctrl-C, and by `swarm clean`\n"
                 "after a crash (docs/DEPLOYMENT.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "netns", "container"}));
  cmd.add_option("--agent-arg", flags.agent_args,
                 "ID:ARG: pass ARG to agent ID's process (repeatable), e.g. --agent-arg 3:--request-help=20:3")
      ->check([](const std::string& v) {
        const auto colon = v.find(':');
        if (colon == std::string::npos || colon == 0 || colon > 9 || colon + 1 == v.size() ||
            v.find_first_not_of("0123456789") != colon)
          return std::string("expected ID:ARG, got '" + v + "'");
        return std::string();
      })
      ->allow_extra_args(false);
}

void RunCheckFlags::apply(launcher::RunOptions& opts) const {
  for (const auto& a : agent_args) {  // checked as ID:ARG (ID of at most 9 digits) above
    const auto colon = a.find(':');
    opts.agent_args.emplace_back(std::stoi(a.substr(0, colon)), a.substr(colon + 1));
  }
  if (observers) opts.sets.push_back("observers.count=" + std::to_string(*observers));
  if (ros2) opts.sets.push_back("dds.naming=ros2");
}

std::string suggest_option(const CLI::App& app, int argc, char** argv) {
  // The (nested) subcommand named on the line, else the app itself.
  const CLI::App* cmd = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind('-', 0) == 0) continue;
    for (const CLI::App* sub : cmd->get_subcommands([](const CLI::App*) { return true; }))
      if (sub->get_name() == a) {
        cmd = sub;
        break;
      }
  }
  std::vector<std::string> names = {"--help"};
  for (const CLI::Option* o : cmd->get_options())
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--") continue;
    a = a.substr(0, a.find('='));
    if (std::find(names.begin(), names.end(), a) != names.end()) continue;
    std::string best;
    std::size_t best_d = std::string::npos;
    for (const auto& n : names) {
      const bool prefix = a.size() >= 4 && n.compare(0, a.size(), a) == 0;  // --agent for --agents
      const std::size_t d = prefix ? 1 : scenario::edit_distance(a, n);
      if (d < best_d) best_d = d, best = n;
    }
    std::string where;
    for (const CLI::App* c = cmd; c != nullptr; c = c->get_parent())
      where = c->get_name() + (where.empty() ? "" : " ") + where;
    if (!best.empty() && best_d <= std::max<std::size_t>(2, a.size() / 3))
      return where + ": unknown option " + a + " (did you mean " + best + "?)";
    return where + ": unknown option " + a + " (see " + where + " --help)";
  }
  return "";
}

}  // namespace swarm::cli
