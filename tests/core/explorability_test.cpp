#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/erf.hpp"
#include "swarm/core/explorability.hpp"
#include "swarm/core/random.hpp"

using namespace swarm::core;

TEST(Explorability, FalseWalkOfAGradientStepIsHalfTheComplementOfPSup) {
  // Prop. 3.1.5 with Prop. 3.2.5: a gradient step has Pr(FW) = (1 - p_sup) / 2.
  for (double sigma : {0.1, 1.0, 3.0})
    for (double step : {0.5, 1.0, 2.0}) {
      const double grad = 4.0, eps = 0.5;
      const double p = p_sup_gradient(step, grad, eps, sigma);
      EXPECT_NEAR(false_walk_seeking(step * grad, eps, sigma), 0.5 * (1.0 - p), 1e-15);
      EXPECT_NEAR(false_walk_seeking(-step * grad, eps, sigma), 0.5 * (1.0 - p), 1e-15);
    }
  EXPECT_NEAR(false_walk_strolling(0.0, 1.0, 0.7), 0.5 * (1.0 - p_sup_level_curve(1.0, 0.7)), 1e-15);
}

TEST(Explorability, ProbabilitiesOfEq2To4MatchMonteCarlo) {
  swarm::Rng rng(7);
  const double sigma = 0.8, eps = 0.5, dz = 1.1;
  int above = 0, below = 0, within = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double d = dz + rng.normal(0.0, sigma) - rng.normal(0.0, sigma);
    above += d > eps;
    below += d < -eps;
    within += std::fabs(d) <= eps;
  }
  const double tol = 4.0 * std::sqrt(0.25 / n);
  EXPECT_NEAR(above / double(n), prob_rise_above(dz, eps, sigma), tol);
  EXPECT_NEAR(below / double(n), prob_fall_below(dz, eps, sigma), tol);
  EXPECT_NEAR(within / double(n), prob_within(dz, eps, sigma), tol);
}

TEST(Explorability, CoherenceTestSwitchesAtTheBoundOfEq5) {
  const double eps = 1.0, eps_plus = 3.0, p = 0.9;
  const double bound = (eps_plus - eps) / (2.0 * erfinv(p));
  EXPECT_TRUE(*is_coherent_seeking(eps_plus, eps, bound * (1 - 1e-9), p));
  EXPECT_FALSE(*is_coherent_seeking(eps_plus, eps, bound * (1 + 1e-9), p));
  // At the bound the false-walk probability is exactly (1 - p)/2 (Prop. 3.1.5).
  EXPECT_NEAR(false_walk_seeking(eps_plus, eps, bound), 0.5 * (1.0 - p), 1e-14);
}

TEST(Explorability, LargestSigmaForStrollingSolvesEq6WithEquality) {
  const double eps = 1.0, p = 0.8;
  for (double eps0 : {0.0, 0.2, 0.6}) {
    const double s = *max_sigma_strolling(eps0, eps, p);
    EXPECT_NEAR(std::erf((eps - eps0) / (2 * s)) + std::erf((eps + eps0) / (2 * s)), 1.0 + p, 1e-12);
    EXPECT_TRUE(*is_coherent_strolling(eps0, eps, s * 0.999, p));
    EXPECT_FALSE(*is_coherent_strolling(eps0, eps, s * 1.001, p));
  }
}

TEST(Explorability, SmallestStepAndResolutionInvertPSup) {
  const double grad = 2.5, eps = 0.3, sigma = 0.4, p = 0.95;
  const double step = *min_step_seeking(grad, eps, sigma, p);
  EXPECT_NEAR(p_sup_gradient(step, grad, eps, sigma), p, 1e-13);
  const double res = *min_resolution_strolling(sigma, p);
  EXPECT_NEAR(p_sup_level_curve(res, sigma), p, 1e-13);
  const double smax = *max_sigma_seeking(step * grad, eps, p);
  EXPECT_NEAR(smax, sigma, 1e-13);
}

TEST(Explorability, RejectsBadArgumentsWithTypedErrors) {
  EXPECT_EQ(max_sigma_seeking(2.0, 1.0, 1.0).error().code, swarm::ErrorCode::InvalidArgument);
  EXPECT_EQ(max_sigma_seeking(0.5, 1.0, 0.5).error().code, swarm::ErrorCode::Infeasible);
  EXPECT_EQ(is_coherent_seeking(2.0, 1.0, -1.0, 0.5).error().code, swarm::ErrorCode::InvalidArgument);
  EXPECT_EQ(p_sup_gradient(0.1, 1.0, 1.0, 1.0), 0.0);  // no coherent gradient step exists
}
