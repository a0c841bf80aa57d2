#pragma once
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "swarm/export/run_export.hpp"

namespace swarm::cli {
// The one catch of every subcommand: runs body and returns its exit code; a ScenarioError or a
// DatabaseError prints its message and gives 2, any other exception 1. With `json` (the
// command's --json), the error is also printed on stdout as the command's one JSON object:
// {"error": {"kind": "bad_input" | "bad_database" | "failure", "message": ..., and for a
// scenario error "file", "line", "key", "reason"}, "exit_code": N}.
int guarded(const std::function<int()>& body, bool json = false);

// Each adds one subcommand to `app`; its callback sets `exit_code`.
void add_run(CLI::App& app, int& exit_code);
void add_scenarios(CLI::App& app, int& exit_code);
void add_analyze(CLI::App& app, int& exit_code);
void add_report(CLI::App& app, int& exit_code);
void add_check(CLI::App& app, int& exit_code);
void add_sweep(CLI::App& app, int& exit_code);    // cmd_sweep.cpp
void add_bench(CLI::App& app, int& exit_code);    // cmd_bench.cpp
void add_fault(CLI::App& app, int& exit_code);    // cmd_fault.cpp
void add_clean(CLI::App& app, int& exit_code);    // cmd_clean.cpp
void add_compose(CLI::App& app, int& exit_code);  // cmd_compose.cpp
void add_export(CLI::App& app, int& exit_code);   // cmd_export.cpp

// One line on what an export wrote: "mcap: PATH (1.2 MB, N messages on M channels)".
std::string export_line(const exporter::ExportResult& r);
}  // namespace swarm::cli
