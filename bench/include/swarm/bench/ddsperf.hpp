#pragma once
// Cyclone DDS's own ping-pong, `ddsperf ping` / `ddsperf pong` (Debian's cyclonedds-tools), as
// `swarm bench` runs it beside (a): the best round trip this machine and the shipped Cyclone
// configuration give, 12-byte reliable samples answered in the receiving thread (listener mode)
// or from a waitset. Pure: ddsperf's text in, figures out.
#include <nlohmann/json.hpp>

#include <string>

namespace swarm::bench {

// The figures of `ddsperf ping`'s output: its once-a-second lines "... size 12 mean M min A 50%
// P 90% Q 99% R max B cnt N" (microseconds). The first interval (discovery and warm-up) is left
// out unless it is the only one. Returns {"median_us": the median of the intervals' medians,
// "p99_us": the median of their p99s, "p99_max_us": the largest p99, "roundtrips": the sum of
// their counts, "intervals": how many were used}, or {"error": why} when the text has no
// interval with round trips.
nlohmann::json parse_ddsperf_ping(const std::string& output);

}  // namespace swarm::bench
