#pragma once
// `swarm reproduce`: every thesis experiment (thesis/reference.hpp) run as an in-process sweep
// over seeds 1..N (swarm sweep's episodes, sweep/episodes.hpp) and as one real multi-process
// `swarm run` of the scenario's own seed, each figure put beside the thesis's with its tolerance,
// and the report library's pictures of the run beside the thesis's figures:
//   OUT/REPORT.md    the table and the figures, for a repository or a paper's notes
//   OUT/index.html   the same for a browser (pictures under OUT/figures, runs under OUT/runs)
//   OUT/reproduce.json  the to_json() object
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "swarm/thesis/reference.hpp"

namespace swarm::reproduce {

// The default seed count: the whole default run (15 experiments, their sweeps on 2 cores and
// one multi-process run each) takes about 2 minutes on a 2-core machine, well within the 10
// minutes asked (docs/REPRODUCE.md has the measurement).
inline constexpr std::uint64_t kDefaultSeeds = 50;

struct Options {
  std::uint64_t seeds = kDefaultSeeds;  // in-process episodes per experiment: seeds 1..seeds
  std::vector<std::string> only;        // sections ("6.3.2") or experiment ids ("6.3.1-r5"); empty: all
  std::string out_dir;
  unsigned jobs = 0;          // in-process threads (0: one per core)
  bool runs = true;           // one multi-process run per experiment (its figures)
  std::string scenarios_dir;  // where the shipped scenarios are
};

// The experiments `only` selects, in the thesis's order. Throws std::invalid_argument naming an
// entry that selects nothing and the valid sections and ids.
std::vector<const thesis::Experiment*> select(const std::vector<std::string>& only);

struct Progress {
  double fraction = 0.0;  // of the whole work, by each episode's expected cost
  double elapsed_s = 0.0;
  double eta_s = -1.0;  // seconds left (< 0: not known yet)
  std::string what;     // "sweeps: 212/320 episodes", "run 3/16: thesis-6.3.2-mu1.3"
};
// "[##########..........] 50% sweeps: 160/320 episodes, 1:05, about 1:04 left"
std::string progress_line(const Progress& p, int bar_width = 24);

struct Measured {
  double value = 0.0;           // the median (a rate: the fraction); NaN when no episode gave one
  double p10 = 0.0, p90 = 0.0;  // the spread over episodes (equal to value for one run)
  std::size_t n = 0;            // episodes that gave a value
  std::size_t of = 0;           // episodes that ran
};

struct CheckResult {
  thesis::Check check;
  Measured measured;
  bool pass = false;  // informational checks: always true
};

struct FigureResult {
  thesis::Figure figure;
  std::string file;  // relative to out_dir ("" when the run drew no such picture)
};

struct ExperimentResult {
  const thesis::Experiment* experiment = nullptr;
  std::uint64_t episodes = 0, failed = 0;  // the sweep's
  std::vector<std::string> errors;         // the first failures' reasons (sweep and run)
  double sweep_s = 0.0;                    // the sweep's share of the in-process phase (CPU seconds)
  bool ran = false;                        // the multi-process run happened
  std::uint64_t run_seed = 0;
  std::string run_dir;  // relative to out_dir
  std::string run_error;
  std::string run_outcome;  // "reached the source after 306 steps", "|direction error| 4.1 deg, ..."
  double run_s = 0.0;
  std::vector<CheckResult> checks;
  std::vector<FigureResult> figures;
  bool passed = false;  // every check passed and nothing failed to run
};

struct Result {
  std::vector<ExperimentResult> experiments;
  std::uint64_t seeds = 0;
  unsigned jobs = 0;
  double elapsed_s = 0.0, sweeps_s = 0.0, runs_s = 0.0;
  bool interrupted = false;
  bool passed = false;
  std::vector<std::string> files;  // written, relative to out_dir
};

// Runs the selected experiments and writes out_dir's files; `progress` is called from the
// workers (serialised) as episodes finish. Throws std::invalid_argument for a bad `only`,
// std::runtime_error when the files cannot be written. An interrupt (runtime::stop_requested)
// ends the work early: the result says so, and the report files are not written (run folders
// of the runs that happened stay under out_dir/runs).
Result run(const Options& o, const std::function<void(const Progress&)>& progress = {});

nlohmann::json to_json(const Result& r);
std::string markdown(const Result& r);
std::string html(const Result& r);

}  // namespace swarm::reproduce
