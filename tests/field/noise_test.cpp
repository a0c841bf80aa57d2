#include <gtest/gtest.h>

#include <cmath>

#include "stats.hpp"
#include "swarm/field/noise.hpp"

namespace swarm::field {
namespace {

using test::kSamples;
using test::stats_of;

// kSamples noisy readings of z at `step`, minus z.
std::vector<double> noise_samples(const NoiseModel& m, double z, std::uint64_t step, std::uint64_t seed = 42) {
  Rng rng(seed);
  std::vector<double> w;
  for (int i = 0; i < kSamples; ++i) w.push_back(m.sample(z, step, rng) - z);
  return w;
}

NoiseSpec relative(double percent, NoiseSpec::Relative how = NoiseSpec::Relative::Uniform) {
  NoiseSpec s;
  s.kind = NoiseSpec::Kind::RelativePercent;
  s.percent = percent;
  s.relative = how;
  return s;
}

TEST(NoiseModel, NoneLeavesTheValueUnchanged) {
  const NoiseModel m(NoiseSpec{});
  Rng rng(1);
  EXPECT_DOUBLE_EQ(m.sample(12.5, 3, rng), 12.5);
  EXPECT_DOUBLE_EQ(m.variance(12.5, 3), 0.0);
}

TEST(NoiseModel, GaussianNoiseHasZeroMeanAndTheConfiguredSigma) {
  NoiseSpec s;
  s.kind = NoiseSpec::Kind::Gaussian;
  s.sigma = 2.0;
  const NoiseModel m(s);
  const auto st = stats_of(noise_samples(m, 10.0, 0));
  EXPECT_NEAR(st.mean, 0.0, 5 * 2.0 / 100);  // 5 standard errors
  EXPECT_NEAR(st.sd, 2.0, 0.05);
  EXPECT_DOUBLE_EQ(m.variance(10.0, 0), 4.0);
  // A normal sample of 10k reaches beyond 3 sigma but not absurdly far.
  EXPECT_GT(st.max, 6.0);
  EXPECT_LT(st.max, 2.0 * 5.5);
}

TEST(NoiseModel, UniformNoiseStaysWithinItsHalfWidthWithVarianceAThirdOfItsSquare) {
  NoiseSpec s;
  s.kind = NoiseSpec::Kind::Uniform;
  s.half_width = 3.0;
  const NoiseModel m(s);
  const auto st = stats_of(noise_samples(m, -7.0, 5));
  EXPECT_GE(st.min, -3.0);
  EXPECT_LE(st.max, 3.0);
  EXPECT_LT(st.min, -2.95);
  EXPECT_GT(st.max, 2.95);
  EXPECT_NEAR(st.mean, 0.0, 5 * std::sqrt(3.0) / 100);
  EXPECT_NEAR(st.sd, std::sqrt(3.0), 0.03);
  EXPECT_DOUBLE_EQ(m.variance(-7.0, 5), 3.0);
}

TEST(NoiseModel, RelativeNoiseIsUniformWithinThePercentOfTheFieldValue) {
  const NoiseModel m(relative(5));
  for (const double z : {200.0, -80.0}) {
    const double hw = 0.05 * std::abs(z);
    const auto st = stats_of(noise_samples(m, z, 0));
    EXPECT_GE(st.min, -hw);
    EXPECT_LE(st.max, hw);
    EXPECT_GT(st.max, 0.98 * hw);
    EXPECT_NEAR(st.mean, 0.0, 5 * hw / std::sqrt(3.0) / 100);
    EXPECT_NEAR(st.sd, hw / std::sqrt(3.0), 0.02 * hw);
    EXPECT_DOUBLE_EQ(m.variance(z, 0), hw * hw / 3.0);
  }
  Rng rng(3);
  EXPECT_DOUBLE_EQ(m.sample(0.0, 0, rng), 0.0);  // no noise where the field is zero
}

TEST(NoiseModel, RelativeGaussianNoiseHasTheStandardDeviationOfThePercent) {
  const NoiseModel m(relative(5, NoiseSpec::Relative::Gaussian));
  const auto st = stats_of(noise_samples(m, 20.0, 0));
  EXPECT_NEAR(st.mean, 0.0, 5 * 1.0 / 100);
  EXPECT_NEAR(st.sd, 1.0, 0.025);
  EXPECT_GT(st.max, 3.0);  // unbounded, unlike the uniform form
  EXPECT_DOUBLE_EQ(m.variance(20.0, 0), 1.0);
}

TEST(NoiseModel, RelativeNoiseFollowsTheStepSchedule) {
  // Thesis Sec. 6.3.2: 5% -> 30% at step 80 -> 5% at step 250.
  NoiseSpec s = relative(5);
  s.schedule = {{80, 30}, {250, 5}};
  const NoiseModel m(s);
  EXPECT_DOUBLE_EQ(m.level(0), 5);
  EXPECT_DOUBLE_EQ(m.level(79), 5);
  EXPECT_DOUBLE_EQ(m.level(80), 30);
  EXPECT_DOUBLE_EQ(m.level(249), 30);
  EXPECT_DOUBLE_EQ(m.level(250), 5);
  EXPECT_DOUBLE_EQ(m.level(100000), 5);
  const double z = 100;
  for (const auto& [step, percent] : {std::pair<std::uint64_t, double>{79, 5}, {80, 30}, {249, 30}, {250, 5}}) {
    const auto st = stats_of(noise_samples(m, z, step));
    EXPECT_LE(st.max, percent + 1e-9) << "step " << step;
    EXPECT_GT(st.max, 0.98 * percent) << "step " << step;
    EXPECT_NEAR(st.sd, percent / std::sqrt(3.0), 0.02 * percent) << "step " << step;
    EXPECT_DOUBLE_EQ(m.variance(z, step), percent * percent / 3.0);
  }
}

TEST(NoiseModel, GaussianScheduleChangesSigma) {
  NoiseSpec s;
  s.kind = NoiseSpec::Kind::Gaussian;
  s.sigma = 0.5;
  s.schedule = {{250, 0.1}, {10, 2.0}};  // out of order on purpose: the model sorts
  const NoiseModel m(s);
  EXPECT_DOUBLE_EQ(m.level(9), 0.5);
  EXPECT_DOUBLE_EQ(m.level(10), 2.0);
  EXPECT_DOUBLE_EQ(m.level(250), 0.1);
  EXPECT_NEAR(stats_of(noise_samples(m, 0.0, 10)).sd, 2.0, 0.05);
  EXPECT_NEAR(stats_of(noise_samples(m, 0.0, 300)).sd, 0.1, 0.0025);
}

// A region's level replaces the one in force (schedule included) for readings taken inside it;
// a 2D field's region ignores z; without a position the regions are not consulted.
TEST(NoiseModel, ARegionSetsTheLevelOfReadingsTakenInsideIt) {
  NoiseSpec s;
  s.kind = NoiseSpec::Kind::Gaussian;
  s.sigma = 0.1;
  s.schedule = {{50, 0.2}};
  NoiseRegion east;
  east.min = Vec3(0, -5, 0);
  east.max = Vec3(10, 5, 0);
  east.level = 3.0;
  s.regions = {east};
  s.dims = 2;
  const NoiseModel m(s);
  const Vec3 inside(4, 0, 7), outside(-1, 0, 0), edge(10, 5, 0);
  EXPECT_DOUBLE_EQ(m.level(0, &inside), 3.0);
  EXPECT_DOUBLE_EQ(m.level(60, &inside), 3.0);
  EXPECT_DOUBLE_EQ(m.level(60, &edge), 3.0);
  EXPECT_DOUBLE_EQ(m.level(0, &outside), 0.1);
  EXPECT_DOUBLE_EQ(m.level(60, &outside), 0.2);
  EXPECT_DOUBLE_EQ(m.level(60), 0.2);
  EXPECT_DOUBLE_EQ(m.variance(1.0, 0, &inside), 9.0);
  Rng rng(5);
  std::vector<double> w;
  for (int i = 0; i < 20000; ++i) w.push_back(m.sample(0.0, 0, rng, &inside));
  EXPECT_NEAR(stats_of(w).sd, 3.0, 0.075);
}

TEST(NoiseModel, TheSameGeneratorStateGivesTheSameSample) {
  const NoiseModel m(relative(5));
  Rng a(99), b(99);
  for (int i = 0; i < 100; ++i) EXPECT_DOUBLE_EQ(m.sample(50.0, i, a), m.sample(50.0, i, b));
}

TEST(NoiseModel, KindsHaveTheirScenarioNames) {
  EXPECT_STREQ(to_string(NoiseSpec::Kind::None), "none");
  EXPECT_STREQ(to_string(NoiseSpec::Kind::Gaussian), "gaussian");
  EXPECT_STREQ(to_string(NoiseSpec::Kind::Uniform), "uniform");
  EXPECT_STREQ(to_string(NoiseSpec::Kind::RelativePercent), "relative");
  EXPECT_STREQ(to_string(NoiseSpec::Relative::Gaussian), "gaussian");
}

}  // namespace
}  // namespace swarm::field
