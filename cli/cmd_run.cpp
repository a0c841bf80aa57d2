#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "swarm/isolation/container.hpp"
#include "swarm/isolation/netns.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::cli {

void add_run(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<launcher::RunOptions>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Run a scenario: start the field service and one process per agent (or per K agents, with\n"
      "--agents-per-process K), show live progress, stop\n"
      "cleanly at the end (or on Ctrl-C), print a summary. Everything of the run (logs, reports, the\n"
      "scenario used, summary.json) goes to the run folder.\n"
      "Exit code: 0 converged, 1 did not converge (process failures are listed in the summary), 2 bad scenario/flag, 130 interrupted.");
  run->add_option("scenario", opts->scenario, "a scenario file, or the name of a shipped one (see `swarm scenarios`)")
      ->required();
  auto checks = std::make_shared<RunCheckFlags>();
  add_run_check_flags(*run, *opts, *checks);
  auto flags = std::make_shared<ScenarioFlags>();
  add_scenario_flags(*run, *flags);
  auto dry_run = std::make_shared<bool>(false);
  run->add_flag(
      "--dry-run", *dry_run,
      "check everything and print what would start (processes, agents, DDS domain, run folder); start nothing");
  run->add_option("--seed", opts->seed, "seed for noise, latency, starts and perturbations (overrides the scenario)");
  run->add_option("--out", opts->out_dir, "run folder (default: runs/<scenario>-<date>-<time>-s<seed>)");
  run->add_flag("--json", opts->json, "print exactly one JSON object on stdout (progress goes to stderr)");
  run->add_flag("--quiet", opts->quiet, "no progress; processes' warnings go to their files in the run folder");
  run->add_option("--domain", opts->domain,
                  "DDS domain of the run (default: a free one, so that concurrent runs never mix)")
      ->check(CLI::Range(0, runtime::kMaxDomain));
  run->add_option("--log-level", opts->log_level, "log level of every process's log file")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  run->add_option("--start-timeout", opts->start_timeout_s,
                  "seconds the world waits for every agent to appear (observers.timeout_s more with outside "
                  "observers: an agent writes its first pose once they are matched)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  run->add_option("--launch-wave", opts->launch_wave,
                  "agents started at once; the next wave starts when these are discovered")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  run->add_option("--image", opts->image,
                  "--isolation container: the image to run (built from this build by\n"
                  "deploy/podman/build-image.sh --tag IMAGE)")
      ->capture_default_str();
  auto exports = std::make_shared<std::vector<std::string>>();
  run->add_option("--export", *exports,
                  "at the end, export the recorded run (repeatable): mcap (RUN/run.mcap) or csv (RUN/csv/); see\n"
                  "`swarm export --help`")
      ->check(CLI::IsMember({"mcap", "csv"}));
  auto view = std::make_shared<bool>(false);
  auto view_flags = std::make_shared<ViewFlags>();
  run->add_flag("--view", *view,
                "watch the run in the browser or in Foxglove while it goes: prints the URL (on stderr); see\n"
                "`swarm view --help`");
  add_view_flags(*run, *view_flags, "view-");
  run->callback([opts, checks, exports, flags, dry_run, view, view_flags, &exit_code] {
    exit_code = guarded(
        [&] {
          opts->sets = flags->all();
          checks->apply(*opts);
          // The run's plan, as --dry-run and `swarm validate` check it: a bad scenario or flag,
          // and nothing starts.
          const launcher::RunPlan plan = launcher::plan_run(*opts);
          // Then whether this machine can isolate the run.
          if (opts->isolation == "netns")
            if (const std::string why = isolation::unavailable_reason(); !why.empty())
              throw scenario::ScenarioError("swarm run", 0, "--isolation", "netns: " + why);
          if (opts->isolation == "container")
            if (const std::string why = isolation::container_unavailable_reason(
                    opts->image, runtime::share_path("deploy/podman/containers.conf"));
                !why.empty())
              throw scenario::ScenarioError("swarm run", 0, "--isolation", "container: " + why);
          if (*dry_run) {
            if (opts->json)
              std::cout << launcher::plan_json(plan).dump(2) << std::endl;
            else
              std::cout << launcher::format_plan(plan) << std::flush;
            return static_cast<int>(runtime::kExitOk);
          }
          // --view: the view must know the run's folder before the run makes it.
          std::unique_ptr<LiveView> live;
          if (*view) {
            if (opts->out_dir.empty()) opts->out_dir = default_run_dir(plan.name, plan.seed);
            live = std::make_unique<LiveView>(opts->out_dir, *view_flags);
            std::cerr << live->banner() << std::endl;
          }
          launcher::RunOutcome out = launcher::run_scenario(*opts);
          if (live) {
            out.summary["view"] = live->url();
            live.reset();
          }
          // --export: after the run, from its run.db; a failed export makes the run's exit code 1.
          std::vector<std::string> lines;
          for (const auto& f : *exports) {
            try {
              exporter::ExportOptions eo;
              eo.library = std::string("swarm ") + SWARM_VERSION;
              const auto r = exporter::export_run(out.summary.value("run_dir", ""), exporter::parse_format(f), eo);
              out.summary["export"][f] = {{"path", r.path}, {"bytes", r.bytes}, {"messages", r.messages}};
              lines.push_back("  export " + export_line(r));
            } catch (const std::exception& e) {
              out.summary["export"][f] = {{"error", e.what()}};
              lines.push_back(std::string("  export ") + f + " failed: " + e.what());
              if (out.exit_code == runtime::kExitOk) out.exit_code = runtime::kExitFailure;
            }
          }
          if (opts->json) {
            std::cout << out.summary.dump(2) << std::endl;
          } else {
            std::cout << launcher::format_summary(out.summary);
            for (const auto& l : lines) std::cout << l << "\n";
            std::cout << std::flush;
          }
          return out.exit_code;
        },
        opts->json);
  });
}

void add_scenarios(CLI::App& app, int& exit_code) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("scenarios", "List the shipped scenarios, one per line: name, then description.");
  cmd->add_flag("--json", *json, "a JSON array of {name, path, description}");
  cmd->callback([json, &exit_code] {
    const auto list = scenario::list_scenarios(runtime::share_path("scenarios"));
    if (*json) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& s : list) a.push_back({{"name", s.name}, {"path", s.path}, {"description", s.description}});
      std::cout << a.dump(2) << std::endl;
    } else {
      std::size_t w = 0;
      for (const auto& s : list) w = std::max(w, s.name.size());
      for (const auto& s : list) std::printf("%-*s  %s\n", static_cast<int>(w), s.name.c_str(), s.description.c_str());
    }
    exit_code = 0;
  });
}

}  // namespace swarm::cli
