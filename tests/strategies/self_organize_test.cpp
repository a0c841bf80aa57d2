// Alg. 6.3.1 S.4: sizing the group of the agent that asks for cooperation.
#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/random.hpp"
#include "swarm/strategies/self_organize.hpp"

namespace swarm::strategies {
namespace {

// An agent that walked straight down a slope of 100 per unit, with small noise.
void straight_path(VecX& y, MatX& path, double noise_sd) {
  Rng rng(5);
  const int m = 30;
  y.resize(m);
  path.resize(2, m);
  for (int j = 0; j < m; ++j) {
    path.col(j) = Vec2(0.1 * j, 0.0);
    y[j] = 1000.0 - 100.0 * 0.1 * j + noise_sd * rng.normal();
  }
}

TEST(SlopeAlongPath, IsTheGradientNormForAnAgentDescendingTheGradient) {
  VecX y;
  MatX path;
  straight_path(y, path, 0.0);
  EXPECT_NEAR(slope_along_path(y, path, 21), 100.0, 1e-9);
  EXPECT_EQ(slope_along_path(y.head(1), path.leftCols(1), 21), 0.0);
}

TEST(ChooseGroup, FormsAGroupOfNminWithTheNearestAgentsWhenTheStepIsCoherentEnough) {
  VecX y;
  MatX path;
  straight_path(y, path, 2.0);
  MatX positions(2, 5);
  positions << 0, 5, 0.5, 9, 0.2, 0, 5, 0.5, 9, -0.1;
  GroupSizing g;
  g.variant = core::NminVariant::Exact;
  g.epsilon = 0.0;
  const GroupChoice c = choose_group(y, path, positions, 0, g);
  ASSERT_TRUE(c.feasible) << c.why;
  EXPECT_EQ(c.n_min, 3);  // clamped to the 2D observable minimum
  EXPECT_EQ(c.members, (std::vector<int>{0, 4, 2}));
}

TEST(ChooseGroup, EveryoneJoinsWhenNoGroupSizeMakesTheStepCoherent) {
  VecX y;
  MatX path;
  straight_path(y, path, 2.0);
  MatX positions = MatX::Random(2, 4);
  GroupSizing g;
  g.variant = core::NminVariant::Exact;
  g.epsilon = 1e6;  // delta_z <= epsilon
  const GroupChoice c = choose_group(y, path, positions, 1, g);
  EXPECT_FALSE(c.feasible);
  EXPECT_FALSE(c.why.empty());
  EXPECT_EQ(c.members.size(), 4u);
  EXPECT_EQ(c.members.front(), 1);
}

TEST(ChooseGroup, DifferenceRmsTakesTheRmsOfTheReadingDifferencesAndEveryChoiceIsNamed) {
  VecX y;
  MatX path;
  straight_path(y, path, 0.0);  // every step changes the reading by exactly -10
  MatX positions(2, 5);
  positions << 0, 5, 0.5, 9, 0.2, 0, 5, 0.5, 9, -0.1;
  GroupSizing g;
  g.variant = core::NminVariant::Exact;
  g.epsilon = 0.0;
  g.delta_z = core::DeltaZEstimate::DifferenceRms;
  y[0] += 3.0;  // the path's first difference becomes -13: RMS over the whole path
  const GroupChoice c = choose_group(y, path, positions, 0, g);
  EXPECT_NEAR(c.delta_z, std::sqrt((13.0 * 13.0 + 28 * 100.0) / 29.0), 1e-9);
  EXPECT_EQ(c.estimators, "eq. (102) exact, sigma detrended, |dz| difference_rms");
  g.variant = core::NminVariant::Thesis;
  g.estimator = core::NoiseEstimator::SampleVariance;
  g.delta_z = core::DeltaZEstimate::StepTimesGradient;
  EXPECT_EQ(describe(g), "eq. (102) thesis, sigma sample_variance_eq46, |dz| step_gradient");
}

// An infeasible size says which estimates made it so.
TEST(ChooseGroup, AnInfeasibleSizeNamesTheEstimators) {
  VecX y;
  MatX path;
  straight_path(y, path, 2.0);
  MatX positions(2, 3);
  positions << 0, 1, 2, 0, 0, 0;
  GroupSizing g;
  g.variant = core::NminVariant::Exact;
  g.epsilon = 1e6;  // no step is coherent at this resolution
  const GroupChoice c = choose_group(y, path, positions, 0, g);
  EXPECT_FALSE(c.feasible);
  EXPECT_NE(c.why.find("sigma from detrended, |dz| from step_gradient"), std::string::npos) << c.why;
  EXPECT_EQ(c.members.size(), 3u);
}

}  // namespace
}  // namespace swarm::strategies
