#pragma once
// Cyclone DDS's own ping-pong, `ddsperf ping` / `ddsperf pong` (Debian's cyclonedds-tools), as
// `swarm bench` runs it beside (a): the best round trip this machine and the shipped Cyclone
// configuration give, 12-byte reliable samples answered in the receiving thread (listener mode)
// or from a waitset. Pure: ddsperf's text in, figures out.
#include <nlohmann/json.hpp>

#include <string>

namespace swarm::bench {

// The figures of `ddsperf ping`'s output: its once-a-second lines "[PID] T ... size 12 mean M min
// A 50% P 90% Q 99% R max B cnt N" (microseconds). ddsperf prints half of each round trip, an
// estimate of one way (its process_pong records (now - the ping's source timestamp) / 2), so the
// round trips are twice what it prints. The evidence is in every run: a ping goes out only once
// the pong of the last one is in, so N round trips fill an interval of T seconds, N x 2M = T
// (`roundtrip_time_share`, about 1; it would be 0.5 if the printed figures were round trips).
// The first interval (discovery and warm-up) is left out unless it is the only one. Returns
// {"median_us": the median of the intervals' round-trip medians, "p99_us": the median of their
// p99s, "p99_max_us": the largest p99, "printed_median_us": the median as ddsperf printed it (half),
// "roundtrips": the sum of their counts, "intervals": how many were used, "roundtrip_time_share":
// the share of the intervals' time their round trips account for}, or {"error": why} when the text
// has no interval with round trips.
nlohmann::json parse_ddsperf_ping(const std::string& output);

}  // namespace swarm::bench
