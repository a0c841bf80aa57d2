// swarm: the user's command. Every subcommand teaches with --help; --json gives scripts one JSON
// object on stdout. Exit codes: 0 success, 1 failure (or a mission that did not complete),
// 2 bad usage or input (nothing was started), 130 interrupted.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "swarm/runtime/signals.hpp"

int main(int argc, char** argv) {
  swarm::runtime::install_stop_handlers();  // before any thread: see signals.hpp
  CLI::App app{
      "swarm: cooperative exploration of noisy scalar fields by a swarm of agent processes over\n"
      "Cyclone DDS (loopback only by default). Run a scenario, list the shipped ones, or analyse the\n"
      "thesis's mathematics.\n\n"
      "  swarm run bowl                      the demo: 3 agents descend the thesis's bowl\n"
      "  swarm validate FILE                 every error of a scenario file, before a run\n"
      "  swarm scenarios                     the shipped scenarios, one per line\n"
      "  swarm analyze nmin --sigma 341 ...  N_min and friends (see swarm analyze --help)\n"
      "  swarm report RUN                    pictures of a recorded run\n"
      "  swarm check RUN                     the invariants of a recorded run\n"
      "  swarm export RUN --format mcap      a recorded run for Foxglove (or --format csv, for pandas)\n"
      "  swarm view RUN                      watch a run (live or finished) in the browser or in Foxglove\n",
      "swarm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("swarm ") + SWARM_VERSION);
  int exit_code = 0;
  swarm::cli::add_run(app, exit_code);
  swarm::cli::add_scenarios(app, exit_code);
  swarm::cli::add_analyze(app, exit_code);
  swarm::cli::add_report(app, exit_code);
  swarm::cli::add_check(app, exit_code);
  swarm::cli::add_sweep(app, exit_code);
  swarm::cli::add_bench(app, exit_code);
  swarm::cli::add_fault(app, exit_code);
  swarm::cli::add_clean(app, exit_code);
  swarm::cli::add_compose(app, exit_code);
  swarm::cli::add_export(app, exit_code);
  swarm::cli::add_validate(app, exit_code);
  swarm::cli::add_runs(app, exit_code);
  swarm::cli::add_completion(app, exit_code);
  swarm::cli::add_reproduce(app, exit_code);
  swarm::cli::add_view(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0) {
      const bool unexpected = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr;
      if (const std::string hint = unexpected ? swarm::cli::suggest_option(app, argc, argv) : std::string();
          !hint.empty()) {
        std::fprintf(stderr, "error: %s\n", hint.c_str());
        return 2;
      }
      if (argc == 1) {  // `swarm` alone
        std::string names;
        for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
          names += (names.empty() ? "" : ", ") + sub->get_name();
        std::fprintf(stderr, "swarm: give a command: %s\n(swarm --help explains them; swarm run bowl is the demo)\n",
                     names.c_str());
        return 2;
      }
    }
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}
