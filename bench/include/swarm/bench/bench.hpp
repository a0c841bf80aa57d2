#pragma once
// `swarm bench`: swarm's figures beside raw Cyclone DDS, measured in the same run
// (README "Performance"). Every figure comes with the command-line pattern that made it
// and, where plain DDS has the same pattern, the raw figure and the ratio.
#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "swarm/bench/scaling.hpp"

namespace swarm::bench {

struct BenchOptions {
  bool quick = false;   // a small subset, for CI (< 1-2 min)
  std::string out_dir;  // folder of every run (default runs/bench-<date>-<time>)
  std::set<std::string>
      only;  // empty: all of roundtrip, latency, lockstep, wallclock, startup, formation, secure, pack, idle
  std::function<void(const std::string&)> progress;  // one line per step, may be empty
  // `--scaling` (scaling.hpp): the start-up curve over these sizes (unset: default_scaling_sizes),
  // each size given up on after scaling_timeout_s (0: 170 s, 60 s with quick).
  bool scaling = false;
  std::optional<std::vector<ScalingSize>> scaling_sizes, scaling_packed;
  double scaling_timeout_s = 0.0;
  // (a) and (b) with the processors' idle states held at polling (/dev/cpu_dma_latency at 0 while
  // they run, as cyclictest does): on this VM a round trip that finds a core halted costs 60-70 us
  // more, and which phase of a run finds them halted decides the ratios. False: as the machine is.
  bool poll_idle = true;
};

// Runs the benchmarks and returns one JSON object (see README "Performance" for its keys).
// Throws std::runtime_error when a process cannot be started at all.
nlohmann::json run_bench(const BenchOptions& opts);

// The table a user reads.
std::string format_bench(const nlohmann::json& result);

}  // namespace swarm::bench
