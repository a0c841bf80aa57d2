#pragma once
// Order statistics of a sample, the one definition behind every median, p90 and p99 that swarm
// prints (sweeps, reproduce, reports, bench, run summaries): the q-quantile by linear
// interpolation between the order statistics at q (n - 1) (Hyndman and Fan's type 7, the default
// of numpy and R), so the median of an even sample is the mean of its two middle values. NaN
// values are not part of the sample. An empty sample (or q outside [0, 1]) has no quantile:
// nullopt, never a made-up 0 or a silent NaN.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace swarm::core {

inline std::optional<double> quantile(std::vector<double> v, double q) {
  if (!(q >= 0.0 && q <= 1.0)) return std::nullopt;
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return std::nullopt;
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const double a = v[lo];
  if (hi == lo || pos == static_cast<double>(lo)) return a;
  const double b = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(hi), v.end());
  return a + (pos - static_cast<double>(lo)) * (b - a);
}

inline std::optional<double> median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

}  // namespace swarm::core
