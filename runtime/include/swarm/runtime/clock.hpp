#pragma once
#include <chrono>

namespace swarm::runtime {

using SteadyClock = std::chrono::steady_clock;

// Seconds since the Unix epoch (wall clock), the time base every process of a run shares, plus
// the offset of a skew fault (runtime/faults.hpp).
double wall_seconds();
// Sleeps until a steady-clock time point, waking early if a stop was requested.
void sleep_until(SteadyClock::time_point t);
// Resident set size of this process in megabytes (from /proc/self/statm).
double rss_mb();

}  // namespace swarm::runtime
