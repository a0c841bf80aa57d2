#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/noise_variance.hpp"
#include "swarm/core/random.hpp"

using namespace swarm::core;
using swarm::MatX;
using swarm::VecX;

namespace {
// An agent walking a straight line through z = (x - 10)^2 + 2 (y - 10)^2 (Sec. 6.3.2's field).
void walk(swarm::Rng& rng, int m, double sigma, VecX& y, MatX& path) {
  y.resize(m);
  path.resize(2, m);
  for (int j = 0; j < m; ++j) {
    const double x = 2.0 + 0.2 * j, yy = 3.0 + 0.1 * j;
    path.col(j) << x, yy;
    y(j) = (x - 10) * (x - 10) + 2 * (yy - 10) * (yy - 10) + rng.normal(0.0, sigma);
  }
}
}  // namespace

TEST(NoiseVariance, SampleVarianceOfEq46MixesTheFieldTrendIntoTheNoise) {
  swarm::Rng rng(1);
  VecX y;
  MatX path;
  walk(rng, 20, 0.5, y, path);
  const auto eq46 = *estimate_noise_variance(y, path, NoiseEstimator::SampleVariance);
  const auto det = *estimate_noise_variance(y, path);
  EXPECT_GT(eq46.variance, 50.0 * 0.25);  // dominated by the field's variation along the path
  EXPECT_LT(std::fabs(det.variance - 0.25), 0.2);
  EXPECT_EQ(det.estimator, NoiseEstimator::Detrended);
  EXPECT_STREQ(to_string(eq46.estimator), "sample_variance_eq46");
}

TEST(NoiseVariance, DetrendedEstimatorIsUnbiasedOverSeeds) {
  double sum = 0.0;
  const int seeds = 400;
  for (int s = 0; s < seeds; ++s) {
    swarm::Rng rng(swarm::derive_seed(5, {static_cast<std::uint64_t>(s)}));
    VecX y;
    MatX path;
    walk(rng, 30, 0.5, y, path);
    sum += estimate_noise_variance(y, path)->variance;
  }
  EXPECT_NEAR(sum / seeds, 0.25, 0.25 * 0.04);
}

TEST(NoiseVariance, LocalWindowsAndAStationaryAgentAreHandled) {
  swarm::Rng rng(2);
  VecX y(40);
  for (int j = 0; j < 40; ++j) y(j) = std::sin(0.3 * j) * 5 + rng.normal(0.0, 0.2);
  const VecX s = VecX::LinSpaced(40, 0.0, 39.0);
  const auto global = *detrended_variance(y, s, DetrendOptions{2, 0});
  const auto local = *detrended_variance(y, s, DetrendOptions{2, 8});
  EXPECT_LT(local.variance, global.variance);  // a local fit follows the non-polynomial field
  const MatX still = MatX::Zero(2, 10);
  VecX y2(10);
  for (int j = 0; j < 10; ++j) y2(j) = 1.0 + rng.normal(0.0, 0.3);
  EXPECT_TRUE(estimate_noise_variance(y2, still).has_value());
  EXPECT_FALSE(detrended_variance(VecX::Ones(3), VecX::LinSpaced(3, 0, 1), DetrendOptions{2, 0}).has_value());
  EXPECT_FALSE(sample_variance_eq46(VecX::Ones(1)).has_value());
}
