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
      "  swarm scenarios                     the shipped scenarios, one per line\n"
      "  swarm analyze nmin --sigma 341 ...  N_min and friends (see swarm analyze --help)\n"
      "  swarm report RUN                    pictures of a recorded run\n"
      "  swarm check RUN                     the invariants of a recorded run\n"
      "  swarm export RUN --format mcap      a recorded run for Foxglove (or --format csv, for pandas)\n",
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}
