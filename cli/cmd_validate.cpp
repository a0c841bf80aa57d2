#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::cli {

// `swarm validate`: every check `swarm run` makes before it starts anything, and every error of
// the file at once.
void add_validate(CLI::App& app, int& exit_code) {
  struct Opts {
    std::string scenario;
    std::optional<int> agents;
    ScenarioFlags flags;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check a scenario as `swarm run` would before it starts anything (the file's keys and values, what\n"
      "the agents accept, the room in a DDS domain), with the overrides given, and list every error.\n"
      "Exit code: 0 valid, 2 not valid (every error is printed, each with its file, line and key).");
  cmd->add_option("scenario", o->scenario, "a scenario file, or the name of a shipped one (see `swarm scenarios`)");
  cmd->add_option("--agents", o->agents, "number of agents (overrides the scenario)")->check(whole_number(1, 100000));
  add_scenario_flags(*cmd, o->flags);
  cmd->add_flag("--json", o->json, "print one JSON object: valid, errors [{file, line, key, message}], the plan");
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&] {
      if (o->scenario.empty()) {
        std::fprintf(stderr,
                     "error: swarm validate needs a scenario: a YAML file or a shipped scenario's name, e.g.\n"
                     "  swarm validate bowl\n  swarm validate my.yaml --set stop.max_steps=50\n"
                     "(`swarm scenarios` lists the shipped ones)\n");
        return static_cast<int>(runtime::kExitUsage);
      }
      launcher::RunOptions ro;
      ro.scenario = o->scenario;
      ro.agents = o->agents;
      ro.sets = o->flags.all();
      std::vector<scenario::ScenarioError> errors;
      std::optional<launcher::RunPlan> plan;
      try {
        plan = launcher::plan_run(ro);
      } catch (const scenario::ScenarioError& e) {
        errors = e.errors();
      }
      if (o->json) {
        nlohmann::json j = {{"valid", errors.empty()}, {"errors", nlohmann::json::array()}};
        for (const auto& e : errors)
          j["errors"].push_back({{"file", e.file()}, {"line", e.line()}, {"key", e.key()}, {"message", e.message()}});
        if (plan) j["plan"] = launcher::plan_json(*plan);
        std::cout << j.dump(2) << std::endl;
      } else if (plan) {
        std::printf("%s: valid (%s: %d agents, %s on a %s field, at most %llu steps)\n", plan->scenario_path.c_str(),
                    plan->name.c_str(), plan->agents, plan->strategy.c_str(), plan->field.c_str(),
                    static_cast<unsigned long long>(plan->max_steps));
      } else {
        for (const auto& e : errors) std::fprintf(stderr, "error: %s\n", e.what());
        std::fprintf(stderr, "%zu %s\n", errors.size(), errors.size() == 1 ? "error" : "errors");
      }
      return static_cast<int>(errors.empty() ? runtime::kExitOk : runtime::kExitUsage);
    });
  });
}

}  // namespace swarm::cli
