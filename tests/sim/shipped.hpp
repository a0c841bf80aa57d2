#pragma once
// What the in-process mission tests share: the shipped scenarios and a median.
#include <algorithm>
#include <string>
#include <vector>

#include "swarm/scenario/scenario.hpp"

namespace swarm::testing {

inline scenario::Scenario shipped(const std::string& name) {
  return scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// The median (the mean of the middle two for an even count); -1 for none.
inline double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace swarm::testing
