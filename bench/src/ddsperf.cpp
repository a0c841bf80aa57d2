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
      R"(size (\d+) mean ([0-9.]+)us min ([0-9.]+)us 50% ([0-9.]+)us 90% ([0-9.]+)us 99% ([0-9.]+)us max ([0-9.]+)us cnt (\d+))");
  struct Interval {
    double p50, p99;
    std::uint64_t count;
  };
  std::vector<Interval> intervals;
  std::istringstream in(output);
  std::string text;
  while (std::getline(in, text)) {
    std::smatch m;
    if (!std::regex_search(text, m, line)) continue;
    const std::uint64_t count = std::stoull(m[8].str());
    if (count > 0) intervals.push_back({std::stod(m[4].str()), std::stod(m[6].str()), count});
  }
  if (intervals.empty()) return {{"error", "ddsperf printed no interval with round trips"}};
  if (intervals.size() > 1) intervals.erase(intervals.begin());
  std::vector<double> p50, p99;
  std::uint64_t roundtrips = 0;
  for (const auto& i : intervals) {
    p50.push_back(i.p50);
    p99.push_back(i.p99);
    roundtrips += i.count;
  }
  return {{"median_us", *core::median(p50)},
          {"p99_us", *core::median(p99)},
          {"p99_max_us", *std::max_element(p99.begin(), p99.end())},
          {"roundtrips", roundtrips},
          {"intervals", intervals.size()}};
}

}  // namespace swarm::bench
