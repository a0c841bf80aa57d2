// core::quantile: the one order statistic behind every printed median and percentile.
#include "swarm/core/quantile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace swarm::core {
namespace {

TEST(Quantile, InterpolatesBetweenOrderStatisticsAsNumpyAndRDoByDefault) {
  // numpy.quantile([1, 2, 3, 4], 0.5) = 2.5; numpy.quantile(range(1, 11), 0.9) = 9.1;
  // numpy.quantile([7, 1, 3], 0.25) = 2.0.
  EXPECT_DOUBLE_EQ(*median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(*quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9), 9.1);
  EXPECT_DOUBLE_EQ(*quantile({7, 1, 3}, 0.25), 2.0);
  EXPECT_DOUBLE_EQ(*median({5}), 5.0);
  EXPECT_DOUBLE_EQ(*quantile({2, 9, 4}, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(*quantile({2, 9, 4}, 1.0), 9.0);
}

TEST(Quantile, EqualsTheSortedSampleDefinitionOnRandomSamplesWithTies) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> size(1, 40), value(0, 9);  // small values: many ties
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<double> v(static_cast<std::size_t>(size(rng)));
    for (double& x : v) x = value(rng);
    const double q = trial % 10 == 0 ? 0.5 : unit(rng);
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    const double pos = q * static_cast<double>(s.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const double want = lo + 1 < s.size() ? s[lo] + (pos - static_cast<double>(lo)) * (s[lo + 1] - s[lo]) : s[lo];
    ASSERT_NEAR(*quantile(v, q), want, 1e-12) << "trial " << trial << ", q " << q;
  }
}

TEST(Quantile, HasNoValueForAnEmptySampleOrAQOutsideTheUnitIntervalAndLeavesNanOut) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(median({}).has_value());
  EXPECT_FALSE(median({nan, nan}).has_value());
  EXPECT_FALSE(quantile({1, 2}, -0.1).has_value());
  EXPECT_FALSE(quantile({1, 2}, 1.5).has_value());
  EXPECT_FALSE(quantile({1, 2}, nan).has_value());
  EXPECT_DOUBLE_EQ(*median({nan, 1, 3, nan}), 2.0);
}

}  // namespace
}  // namespace swarm::core
