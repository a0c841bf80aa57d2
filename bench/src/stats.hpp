#pragma once
// Order statistics of a sample (pure).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace swarm::bench {

// The q-quantile (0 <= q <= 1) by the nearest-rank rule; 0 for an empty sample.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size()));
  return v[std::min(v.size() - 1, i)];
}

}  // namespace swarm::bench
