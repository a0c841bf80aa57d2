#pragma once
// A whole sweep (`swarm sweep`): one scenario over many seeds, in process on every core or as one
// real `swarm run` per seed, and what it prints: the summary object (--json), its text form, the
// per-episode list and the --out folder (episodes.csv, sweep.json, histograms). The command
// (cli/cmd_sweep.cpp) only parses flags and prints.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarm/config/scenario.hpp"

namespace swarm::sweep {

enum class Mode { inprocess, dds };
const char* to_string(Mode m);

struct SweepRequest {
  std::string path;  // the scenario's file (--mode dds hands it to swarm run)
  std::uint64_t seeds = 50;
  std::uint64_t first_seed = 1;
  Mode mode = Mode::inprocess;
  unsigned jobs = 0;  // in process: threads, 0 = one per core; --mode dds: always one run at a time
  std::optional<int> agents;
  std::string runs_dir;           // --mode dds: the run folders' parent ("" = swarm run's default)
  std::vector<std::string> sets;  // --set and --max-steps, as swarm run takes them
  std::string out;                // write episodes.csv, sweep.json and the histograms here (a ready folder)
  std::string picture;            // missions: draw the first seed's episode into this folder
  // After each episode, on the episode's thread (calls do not overlap).
  std::function<void(std::size_t finished, std::size_t total, double elapsed_s)> progress;
};

struct SweepResult {
  nlohmann::json summary;  // what `swarm sweep --json` prints (with "files" when --out wrote some)
  nlohmann::json list;     // every episode's result, in seed order (--episodes)
  std::vector<std::string> written;
  std::size_t failed = 0;  // episodes that did not run
  bool interrupted = false;
};

// An --out file that could not be written; what() names it.
struct OutError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Runs the sweep (source seeking, or a mission: track_bearing, surface_curve). Stops taking
// episodes on runtime::stop_requested(). Throws OutError.
SweepResult run_sweep(const scenario::Scenario& sc, const SweepRequest& r);

// The summary as `swarm sweep` prints it without --json.
std::string summary_text(const nlohmann::json& summary);

}  // namespace swarm::sweep
