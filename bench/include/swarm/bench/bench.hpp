#pragma once
// `swarm bench`: swarm's figures beside raw Cyclone DDS, measured in the same run
// (README "Performance"). Every figure comes with the command-line pattern that made it
// and, where plain DDS has the same pattern, the raw figure and the ratio.
#include <nlohmann/json.hpp>

#include <functional>
#include <set>
#include <string>

namespace swarm::bench {

struct BenchOptions {
  bool quick = false;   // a small subset, for CI (< 1-2 min)
  std::string out_dir;  // folder of every run (default runs/bench-<date>-<time>)
  std::set<std::string>
      only;  // empty: all of roundtrip, latency, lockstep, wallclock, startup, formation, secure, pack, idle
  std::function<void(const std::string&)> progress;  // one line per step, may be empty
};

// Runs the benchmarks and returns one JSON object (see README "Performance" for its keys).
// Throws std::runtime_error when a process cannot be started at all.
nlohmann::json run_bench(const BenchOptions& opts);

// The table a user reads.
std::string format_bench(const nlohmann::json& result);

}  // namespace swarm::bench
