#include <algorithm>
#include <charconv>

#include "commands.hpp"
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
          return "must be a whole number from " + std::to_string(min) + " to " + std::to_string(max) + ", got " + v;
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

std::string suggest_option(const CLI::App& app, int argc, char** argv) {
  // The (nested) subcommand named on the line, else the app itself.
  const CLI::App* cmd = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("-", 0) == 0) continue;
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
