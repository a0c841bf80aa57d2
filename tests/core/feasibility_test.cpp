#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/feasibility.hpp"
#include "swarm/core/formation.hpp"
#include "swarm/core/random.hpp"
#include "test_util.hpp"

using namespace swarm::core;
using swarm::MatX;
using swarm::VecX;

namespace {
MatX eye(Eigen::Index n) { return MatX::Identity(n, n); }
double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }
MatX random_offsets(swarm::Rng& rng, int dims, int n) {
  MatX d(dims, n);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < dims; ++a) d(a, i) = rng.uniform(-1.0, 1.0);
  return d.colwise() - d.rowwise().mean();
}
}  // namespace

TEST(CooperativeKalman, SteadyStateMatchesClosedFormForSymmetricFormation) {
  for (int n = 3; n <= 12; ++n)
    for (double a : {0.2, 1.0, 3.0}) {
      const double sv = 0.3, sw = 1.1;
      const MatX c = observation_matrix_from_offsets(regular_polygon(n, a, 0.4));
      auto num = kalman_steady_state(eye(3), c, sv * sv * eye(3), sw * sw * eye(n));
      ASSERT_TRUE(num.has_value());
      auto cf = *kalman_steady_state_symmetric(n, a, sv, sw);
      for (int i = 0; i < 3; ++i) {
        EXPECT_LT(rel(num->posterior(i, i), cf.posterior(i)), 1e-9) << "N=" << n << " a=" << a << " i=" << i;
        EXPECT_LT(rel(num->prior(i, i), cf.prior(i)), 1e-9);
      }
      EXPECT_LT(std::fabs(num->posterior(0, 1)), 1e-12);
    }
}

TEST(CooperativeKalman, SteadyStateMatchesGeneralClosedFormForRandomFormations) {
  swarm::Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const int dims = 2 + trial % 2, n = dims + 1 + trial % 6;
    const MatX c = observation_matrix_from_offsets(random_offsets(rng, dims, n));
    const double v = 0.05, w = 0.4;
    auto num = kalman_steady_state(eye(dims + 1), c, v * eye(dims + 1), w * eye(n));
    auto cf = kalman_steady_state_closed_form(c, v, w);
    ASSERT_TRUE(num.has_value());
    ASSERT_TRUE(cf.has_value());
    EXPECT_LT((num->posterior - cf->posterior).norm() / cf->posterior.norm(), 1e-9);
    EXPECT_TRUE(swarm::test::is_spd(num->posterior));
  }
}

TEST(CooperativeKalman, PrintedEq43DisagreesWithTheRiccatiWhereTheErratumMatters) {
  // MISSION errata: the printed P(1) has sigma_3^2 in place of the first sigma_2^2 under the root.
  const int n = 4;
  const double a = 0.5, sv = 0.2, sw = 1.0;
  const VecX printed = kalman_posterior_as_printed(n, a, sv, sw);
  const auto num = *kalman_steady_state(eye(3), observation_matrix_from_offsets(regular_polygon(n, a)),
                                        sv * sv * eye(3), sw * sw * eye(n));
  EXPECT_GT(rel(printed(0), num.posterior(0, 0)), 0.1);
  EXPECT_LT(rel(printed(1), num.posterior(1, 1)), 1e-9);  // the gradient entries were right
}

TEST(CooperativeKalman, SteadyStateOfAnUnobservableFormationIsReportedNotConverged) {
  const MatX c = observation_matrix_from_offsets(line_formation(4, 0.5, VecX::Unit(2, 0)));
  auto num = kalman_steady_state(eye(3), c, 0.01 * eye(3), eye(4), RiccatiOptions{5000, 1e-15});
  ASSERT_FALSE(num.has_value());
  EXPECT_EQ(num.error().code, swarm::ErrorCode::NotConverged);
  EXPECT_EQ(kalman_steady_state_closed_form(c, 0.01, 1.0).error().code, swarm::ErrorCode::NotObservable);
}

TEST(CooperativeHinf, SteadyStateMatchesCorrectedEq32ForSymmetricFormation) {
  for (int n = 3; n <= 10; ++n)
    for (double a : {0.3, 2.0}) {
      const double q = 1.0, v = 0.01, w = 0.01;
      const double gamma = 1.5 * *gamma_bound_symmetric(n, a, q, w);
      const MatX c = observation_matrix_from_offsets(regular_polygon(n, a));
      auto r = hinf_riccati(eye(3), c, q * eye(3), v * eye(3), w * eye(n), gamma, 0.5 * v * eye(3));
      ASSERT_TRUE(r.feasible) << "N=" << n;
      const VecX cf = *hinf_steady_state_symmetric(n, a, q, v, w, gamma);
      for (int i = 0; i < 3; ++i) EXPECT_LT(rel(r.p(i, i), cf(i)), 1e-9) << "N=" << n << " a=" << a;
      const MatX gen = *hinf_steady_state_closed_form(c, q, v, w, gamma);
      EXPECT_LT((gen - r.p).norm() / gen.norm(), 1e-9);
    }
}

TEST(CooperativeHinf, ExactFeasibilityThresholdEqualsCorrectedEq31ForSymmetricFormation) {
  const double q = 1.0, v = 0.01, w = 0.01;
  for (int n : {3, 5, 8})
    for (double a : {0.2, 3.0}) {
      const MatX c = observation_matrix_from_offsets(regular_polygon(n, a));
      const double thr = *gamma_threshold(eye(3), c, q * eye(3), v * eye(3), w * eye(n), 0.5 * v * eye(3));
      const double b31 = *gamma_bound_symmetric(n, a, q, w);
      EXPECT_LT(rel(thr, b31), 1e-4) << "N=" << n << " a=" << a;
      EXPECT_GE(thr, b31 * (1 - 1e-12));
      // Just below the threshold the recursion loses S_k > 0 or diverges.
      EXPECT_FALSE(hinf_riccati(eye(3), c, q * eye(3), v * eye(3), w * eye(n), 0.98 * b31, 0.5 * v * eye(3)).feasible);
    }
}

TEST(CooperativeHinf, Eq23IsASufficientBoundAboveTheExactThreshold) {
  swarm::Rng rng(31);
  int checked = 0;
  for (int trial = 0; trial < 14; ++trial) {
    const int n = 3 + trial % 6;
    const MatX d = 3.0 * random_offsets(rng, 2, n);
    const MatX c = observation_matrix_from_offsets(d);
    const double q = 0.5, v = 0.02, w = 0.1;
    auto b23 = gamma_bound_arbitrary(d, q, w);
    const double beig = *gamma_bound_eigen(c, q, w);
    const double thr = *gamma_threshold(eye(3), c, q * eye(3), v * eye(3), w * eye(n), 0.5 * v * eye(3));
    EXPECT_LT(rel(thr, beig), 1e-4);
    if (b23) {
      ++checked;
      EXPECT_GE(*b23, beig * (1 - 1e-12));
      EXPECT_TRUE(hinf_riccati(eye(3), c, q * eye(3), v * eye(3), w * eye(n), *b23 * 1.001, 0.5 * v * eye(3)).feasible);
    } else {
      EXPECT_EQ(b23.error().code, swarm::ErrorCode::Infeasible);
    }
  }
  EXPECT_GT(checked, 2);
}

TEST(CooperativeHinf, Eq23ReportsInfeasibleWhenDiagonalDominanceCannotHold) {
  // A tiny formation: sum d_ij^2 is below |sum d_i1 d_i2|... here below zero margin for any gamma.
  const MatX d = regular_polygon(3, 0.01);
  auto b = gamma_bound_arbitrary(d, 1.0, 1.0);
  ASSERT_TRUE(b.has_value());  // symmetric: off-diagonals vanish, so it is finite
  MatX skew(2, 3);
  skew << 0.1, -0.1, 0.0, 0.1, -0.1, 0.0;  // collinear along the diagonal: |sum d1 d2| = sum d1^2
  EXPECT_EQ(gamma_bound_arbitrary(skew, 1.0, 1.0).error().code, swarm::ErrorCode::Infeasible);
}

TEST(CooperativeHinf, BoundsRejectBadArguments) {
  EXPECT_EQ(gamma_bound_symmetric(0, 1.0, 1.0, 1.0).error().code, swarm::ErrorCode::InvalidArgument);
  EXPECT_EQ(hinf_steady_state_symmetric(3, 1.0, 1.0, 1.0, 1.0, 0.01).error().code, swarm::ErrorCode::Infeasible);
}
