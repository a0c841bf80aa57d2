#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/feasibility.hpp"
#include "swarm/core/formation.hpp"
#include "swarm/core/random.hpp"

using namespace swarm::core;
using swarm::Mat2X;
using swarm::Mat3X;
using swarm::MatX;
using swarm::VecX;

TEST(JacobiTransform, IsOrthonormalAndRoundTripsForTwoToTwelveAgents) {
  swarm::Rng rng(1);
  for (int n = 2; n <= 12; ++n) {
    const MatX phi = jacobi_orthonormal(n);
    EXPECT_LT((phi.transpose() * phi - MatX::Identity(n, n)).norm(), 1e-13) << n;
    EXPECT_LT((jacobi_transform(n) * jacobi_inverse(n) - MatX::Identity(n, n)).norm(), 1e-13) << n;
    for (int dims : {2, 3}) {
      MatX r(dims, n);
      for (int i = 0; i < n; ++i)
        for (int a = 0; a < dims; ++a) r(a, i) = rng.uniform(-5, 5);
      const MatX j = to_jacobi(r);
      EXPECT_LT((j.col(0) - r.rowwise().mean()).norm(), 1e-13);  // column 0 is r_c
      EXPECT_LT((from_jacobi(j) - r).norm(), 1e-12);             // eq. (41)
      // Decoupled kinetic energy: sum |r_i|^2 = N |r_c|^2 + sum |q_j|^2.
      EXPECT_NEAR(r.squaredNorm(), n * j.col(0).squaredNorm() + j.rightCols(n - 1).squaredNorm(), 1e-9);
    }
  }
}

TEST(JacobiTransform, ReproducesTheThreeAgentVectorsOfEq38) {
  MatX r(2, 3);
  r << 1.0, 2.0, -0.5, 0.3, -1.0, 2.0;
  const MatX j = to_jacobi(r);
  EXPECT_LT((j.col(1) - std::sqrt(2.0) / 2.0 * (r.col(1) - r.col(2))).norm(), 1e-14);
  EXPECT_LT((j.col(2) - std::sqrt(6.0) / 6.0 * (2 * r.col(0) - r.col(1) - r.col(2))).norm(), 1e-14);
  // eq. (39) prints the transpose of the matrix of eq. (37).
  MatX printed(3, 3);
  printed << 1.0 / 3, 1.0 / 3, 1.0 / 3, 0, std::sqrt(2.0) / 2, -std::sqrt(2.0) / 2, std::sqrt(6.0) / 3,
      -std::sqrt(6.0) / 6, -std::sqrt(6.0) / 6;
  EXPECT_LT((jacobi_transform(3).transpose() - printed).norm(), 1e-14);
}

TEST(FormationController, ConvergesToAPolygonWhileTheCentreFollowsItsOwnCommand) {
  swarm::Rng rng(2);
  const int n = 5;
  FormationController ctl(regular_polygon(n, 1.0), FormationGains{4.0, 4.0, 10.0});
  const double dt = 0.05;
  ASSERT_TRUE(ctl.stable_step(dt));
  MatX r(2, n), v = MatX::Zero(2, n);
  for (int i = 0; i < n; ++i) r.col(i) << rng.uniform(-3, 3), rng.uniform(-3, 3);
  const VecX ac = (VecX(2) << 0.1, -0.05).finished();
  const VecX c0 = r.rowwise().mean();
  const double e0 = ctl.shape_error(r);
  for (int k = 0; k < 400; ++k) {
    auto s = ctl.step(r, v, ac, dt);
    ASSERT_TRUE(s.has_value());
    r = s->positions;
    v = s->velocities;
  }
  EXPECT_LT(ctl.shape_error(r), 1e-8 * e0);
  const double t = 400 * dt;
  EXPECT_LT((VecX(r.rowwise().mean()) - (c0 + 0.5 * t * t * ac)).norm(), 1e-9);  // the centre is decoupled
}

TEST(FormationController, SaturatesEachJacobiAcceleration) {
  FormationController ctl(regular_polygon(4, 1.0), FormationGains{100.0, 1.0, 0.5});
  MatX r = 10.0 * regular_polygon(4, 1.0, 0.7);
  auto acc = ctl.accelerations(r, MatX::Zero(2, 4), VecX::Zero(2));
  ASSERT_TRUE(acc.has_value());
  const MatX u = to_jacobi(*acc);
  for (int j = 1; j < 4; ++j) EXPECT_LE(u.col(j).norm(), 0.5 + 1e-12);
  EXPECT_FALSE(FormationController(regular_polygon(3, 1.0), FormationGains{400.0, 1.0}).stable_step(0.5));
}

TEST(FormationController, StabilisesTheSixAgentThreeDimensionalLayout) {
  const Mat3X target = six_agent_layout(0.5, 0.4);
  FormationController ctl(target, FormationGains{2.0, 3.0});
  swarm::Rng rng(3);
  MatX r(3, 6), v = MatX::Zero(3, 6);
  for (int i = 0; i < 6; ++i) r.col(i) << rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1);
  for (int k = 0; k < 600; ++k) {
    auto s = *ctl.step(r, v, VecX::Zero(3), 0.05);
    r = s.positions;
    v = s.velocities;
  }
  const MatX rel = r.colwise() - r.rowwise().mean();
  EXPECT_LT((rel - target).norm(), 1e-6);
}

TEST(FormationShapes, AreCentredWithTheExpectedGeometry) {
  for (int n = 1; n <= 9; ++n) {
    const Mat2X p = regular_polygon(n, 2.0);
    EXPECT_LT(p.rowwise().sum().norm(), 1e-12);
    if (n >= 3) {
      const MatX m = p * p.transpose();  // eq. (34)-(36): a^2 N / 2 on the diagonal, 0 off it
      EXPECT_NEAR(m(0, 0), 2.0 * n, 1e-12);
      EXPECT_NEAR(m(1, 1), 2.0 * n, 1e-12);
      EXPECT_NEAR(m(0, 1), 0.0, 1e-12);
      EXPECT_NEAR(p.col(0).norm(), 2.0, 1e-12);
    }
  }
  const MatX l = line_formation(4, 0.5, (VecX(3) << 0, 0, 2).finished());
  EXPECT_LT(l.rowwise().sum().norm(), 1e-12);
  EXPECT_NEAR((l.col(1) - l.col(0)).norm(), 0.5, 1e-12);
  const Mat3X six = six_agent_layout(1.0, 0.5);
  EXPECT_LT(six.rowwise().sum().norm(), 1e-12);
  EXPECT_LT(six.col(5).norm(), 1e-15);  // agent N at the centre
  EXPECT_NEAR(six.col(3).z(), 0.5, 1e-15);
  EXPECT_TRUE(gamma_bound_eigen(observation_matrix_from_offsets(six), 1.0, 1.0).has_value());  // observable in 3D
  EXPECT_FALSE(taubin_layout_admissible(5));
  EXPECT_TRUE(taubin_layout_admissible(6));
  EXPECT_FALSE(taubin_layout_admissible(7));
  EXPECT_EQ(taubin_formation(4, 1.0, 1.0).error().code, swarm::ErrorCode::NotObservable);
}
