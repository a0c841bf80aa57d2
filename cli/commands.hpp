#pragma once
#include <CLI/CLI.hpp>

namespace swarm::cli {
// Each adds one subcommand to `app`; its callback sets `exit_code`.
void add_run(CLI::App& app, int& exit_code);
void add_scenarios(CLI::App& app, int& exit_code);
void add_analyze(CLI::App& app, int& exit_code);
void add_report(CLI::App& app, int& exit_code);
void add_check(CLI::App& app, int& exit_code);
}  // namespace swarm::cli
