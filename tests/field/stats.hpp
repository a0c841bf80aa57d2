#pragma once
// Sample statistics for the distribution tests.
#include <algorithm>
#include <cmath>
#include <vector>

#include "swarm/core/quantile.hpp"

namespace swarm::field::test {

struct Stats {
  double mean = 0, sd = 0, min = 0, max = 0, median = 0;
};

inline Stats stats_of(std::vector<double> x) {
  Stats s;
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / x.size();
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (x.size() - 1));
  std::sort(x.begin(), x.end());
  s.min = x.front();
  s.max = x.back();
  s.median = core::median(x).value_or(std::nan(""));
  return s;
}

constexpr int kSamples = 10000;

}  // namespace swarm::field::test
