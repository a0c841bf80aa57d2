#pragma once
// What the in-process mission tests share: the shipped scenarios, a median and quantiles.
#include <cmath>
#include <string>
#include <vector>

#include "swarm/core/quantile.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::testing {

inline scenario::Scenario shipped(const std::string& name) {
  return scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// The median (core::median: the mean of the middle two for an even count); -1 for none.
inline double median(const std::vector<double>& v) { return core::median(v).value_or(-1.0); }
// The q-quantile (core::quantile); NaN for none.
inline double quantile(const std::vector<double>& v, double q) { return core::quantile(v, q).value_or(std::nan("")); }

}  // namespace swarm::testing
