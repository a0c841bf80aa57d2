#include "swarm/bench/ddsperf.hpp"

#include <algorithm>
#include <cstdint>
#include <regex>
#include <sstream>
#include <vector>

#include "swarm/core/quantile.hpp"

namespace swarm::bench {

nlohmann::json parse_ddsperf_ping(const std::string& output) {
  static const std::regex line(
      R"(^\[\d+\] ([0-9.]+) .*size (\d+) mean ([0-9.]+)us min ([0-9.]+)us 50% ([0-9.]+)us 90% ([0-9.]+)us 99% ([0-9.]+)us max ([0-9.]+)us cnt (\d+))");
  struct Interval {
    double seconds, mean, p50, p99;  // (the latencies as printed: half a round trip)
    std::uint64_t count;
  };
  std::vector<Interval> intervals;
  std::istringstream in(output);
  std::string text;
  double last_t = 0.0;
  while (std::getline(in, text)) {
    std::smatch m;
    if (!std::regex_search(text, m, line)) continue;
    const double t = std::stod(m[1].str());
    const std::uint64_t count = std::stoull(m[9].str());
    if (count > 0)
      intervals.push_back({t - last_t, std::stod(m[3].str()), std::stod(m[5].str()), std::stod(m[7].str()), count});
    last_t = t;
  }
  if (intervals.empty()) return {{"error", "ddsperf printed no interval with round trips"}};
  if (intervals.size() > 1) intervals.erase(intervals.begin());
  std::vector<double> p50, p99;
  std::uint64_t roundtrips = 0;
  double busy_us = 0.0, seconds = 0.0;
  for (const auto& i : intervals) {
    p50.push_back(2.0 * i.p50);
    p99.push_back(2.0 * i.p99);
    roundtrips += i.count;
    busy_us += static_cast<double>(i.count) * 2.0 * i.mean;
    seconds += i.seconds;
  }
  nlohmann::json r = {{"median_us", *core::median(p50)},
                      {"p99_us", *core::median(p99)},
                      {"p99_max_us", *std::max_element(p99.begin(), p99.end())},
                      {"printed_median_us", *core::median(p50) / 2.0},
                      {"roundtrips", roundtrips},
                      {"intervals", intervals.size()}};
  r["roundtrip_time_share"] = seconds > 0.0 ? nlohmann::json(busy_us / (seconds * 1e6)) : nlohmann::json(nullptr);
  return r;
}

}  // namespace swarm::bench
