#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::cli {

// `swarm validate`: every check `swarm run` makes before it starts anything, by the run's own plan
// (launcher::plan_run, as `swarm run --dry-run`), and every error of the file at once.
void add_validate(CLI::App& app, int& exit_code) {
  struct Opts {
    launcher::RunOptions run;
    RunCheckFlags checks;
    ScenarioFlags flags;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check a scenario as `swarm run` would before it starts anything, through the same plan as the run\n"
      "and `swarm run --dry-run`: the file's keys and values, what the agents accept, the room in a DDS\n"
      "domain, and what the run cannot do with the run flags given (a fault aimed at an agent the run does\n"
      "not have, a network-layer fault without --isolation, external agents outside the run or with --secure\n"
      "or --isolation container, pack mode with --secure, --isolation or --agent-arg). Give the flags that\n"
      "you give `swarm run`: without them the check is of `swarm run SCENARIO` alone. It does not look at\n"
      "this machine (root for --isolation netns, podman and the image for --isolation container) or at the\n"
      "run folder; `swarm run --dry-run` checks the machine too.\n"
      "Exit code: 0 valid, 2 not valid (every error is printed, each with its file, line and key), as\n"
      "`swarm run` exits 2 for it.");
  cmd->add_option("scenario", o->run.scenario, "a scenario file, or the name of a shipped one (see `swarm scenarios`)");
  add_run_check_flags(*cmd, o->run, o->checks);
  add_scenario_flags(*cmd, o->flags);
  cmd->add_flag("--json", o->json, "print one JSON object: valid, errors [{file, line, key, message}], the plan");
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&] {
      if (o->run.scenario.empty()) {
        std::fprintf(stderr,
                     "error: swarm validate needs a scenario: a YAML file or a shipped scenario's name, e.g.\n"
                     "  swarm validate bowl\n  swarm validate my.yaml --set stop.max_steps=50\n"
                     "(`swarm scenarios` lists the shipped ones)\n");
        return static_cast<int>(runtime::kExitUsage);
      }
      launcher::RunOptions ro = o->run;
      ro.sets = o->flags.all();
      o->checks.apply(ro);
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
