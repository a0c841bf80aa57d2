#pragma once
#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarm/export/run_export.hpp"
#include "swarm/launcher/run.hpp"

namespace swarm::cli {
// The one catch of every subcommand: runs body and returns its exit code; a ScenarioError or a
// DatabaseError prints its message and gives 2, any other exception 1. With `json` (the
// command's --json), the error is also printed on stdout as the command's one JSON object:
// {"error": {"kind": "bad_input" | "bad_database" | "failure", "message": ..., and for a
// scenario error "file", "line", "key", "reason"}, "exit_code": N}.
int guarded(const std::function<int()>& body, bool json = false);

// The scenario overrides of run, sweep and validate (flags.cpp): --set KEY.PATH=VALUE
// (repeatable) and --max-steps N, a shortcut for --set stop.max_steps=N.
struct ScenarioFlags {
  std::vector<std::string> sets;
  std::uint64_t max_steps = 0;           // 0: the scenario's
  std::vector<std::string> all() const;  // the --set texts, then stop.max_steps=N
};
void add_scenario_flags(CLI::App& cmd, ScenarioFlags& flags);
// The flags of `swarm run` that change what it refuses before it starts, shared with `swarm
// validate` so that validate checks the run it is told of (flags.cpp): --agents,
// --agents-per-process, --dds-config, --observers, --ros2, --secure, --isolation, --agent-arg.
struct RunCheckFlags {
  std::vector<std::string> agent_args;  // ID:ARG texts
  std::optional<int> observers;
  bool ros2 = false;
  // Into opts (after its --set texts): the --agent-arg pairs, --observers and --ros2 as their
  // --set overrides.
  void apply(launcher::RunOptions& opts) const;
};
void add_run_check_flags(CLI::App& cmd, launcher::RunOptions& opts, RunCheckFlags& flags);
// A whole number in [min, max], refused in plain words ("--agents: must be a whole number from
// 1 to 100000, got 0").
CLI::Validator whole_number(std::uint64_t min, std::uint64_t max);
// For a command line that CLI11 refused for arguments it did not expect: "swarm run: unknown
// option --agent (did you mean --agents?)" for the first unknown option of the (nested)
// subcommand given, or "" when every option is known.
std::string suggest_option(const CLI::App& app, int argc, char** argv);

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
void add_validate(CLI::App& app, int& exit_code);    // cmd_validate.cpp
void add_runs(CLI::App& app, int& exit_code);        // cmd_runs.cpp
void add_completion(CLI::App& app, int& exit_code);  // cmd_completion.cpp
void add_reproduce(CLI::App& app, int& exit_code);   // cmd_reproduce.cpp
void add_view(CLI::App& app, int& exit_code);        // cmd_view.cpp

// The view's flags (`swarm view`, and `swarm run --view` with the prefix "view-").
struct ViewFlags {
  int port = 0;  // 0: one the system picks
  std::string bind = "127.0.0.1";
  double rate = 20.0;  // Foxglove replay, steps/s
};
void add_view_flags(CLI::App& cmd, ViewFlags& v, const std::string& prefix);
// The folder `swarm run` makes when --out is not given (runs/NAME-YYYYmmdd-HHMMSS-sSEED, the
// launcher's pattern), for --view, which must know it first.
std::string default_run_dir(const std::string& scenario_name, std::uint64_t seed);
// `swarm run --view`: the view of RUN_DIR/run.db served on a thread of its own while the run
// records (it waits for the database to appear). Throws scenario::ScenarioError when the port
// cannot be used; stops and joins on destruction.
class LiveView {
 public:
  LiveView(const std::string& run_dir, const ViewFlags& flags);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;
  std::string banner() const;  // "swarm view: http://127.0.0.1:PORT/ (Foxglove: ...)"
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace swarm::cli
