// The individual gradient estimator of eq. (50)-(52).
#include <gtest/gtest.h>

#include <deque>

#include "swarm/strategies/gradient.hpp"

using swarm::Vec3;
using namespace swarm::strategies;

namespace {
double linear(const Vec3& r) { return 3.0 * r.x() - 2.0 * r.y() + 1.0; }
}  // namespace

TEST(GradientEstimate, RecoversTheGradientOfALinearFieldExactly) {
  const Vec3 r2(0, 0, 0), r1(0.5, 0.1, 0), r0(0.7, 0.6, 0);
  const auto g = gradient_from_three(r0, linear(r0), r1, linear(r1), r2, linear(r2), 1e-3);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->x(), 3.0, 1e-12);
  EXPECT_NEAR(g->y(), -2.0, 1e-12);
  EXPECT_NEAR(g->z(), 0.0, 1e-12);
}

TEST(GradientEstimate, ApproximatesTheGradientOfAQuadraticForSmallMoves) {
  const auto z = [](const Vec3& r) { return (r.x() - 10) * (r.x() - 10) + 2 * (r.y() - 10) * (r.y() - 10); };
  const Vec3 r2(1, 1, 0), r1(1.01, 1.0, 0), r0(1.01, 1.01, 0);
  const auto g = gradient_from_three(r0, z(r0), r1, z(r1), r2, z(r2), 1e-3);
  ASSERT_TRUE(g.has_value());
  // The true gradient at r0 is (2(x-10), 4(y-10)); the secant estimate is within the curvature x step.
  EXPECT_NEAR(g->x(), 2 * (1.01 - 10), 0.03);
  EXPECT_NEAR(g->y(), 4 * (1.01 - 10), 0.03);
}

TEST(GradientEstimate, ParallelMovesAreSingular) {
  const Vec3 r2(0, 0, 0), r1(0.5, 0.5, 0), r0(1.0, 1.0, 0);
  EXPECT_FALSE(gradient_from_three(r0, linear(r0), r1, linear(r1), r2, linear(r2), 1e-3).has_value());
}

TEST(GradientEstimate, AlongAMoveGivesTheDirectionalDerivative) {
  const Vec3 r1(0, 0, 0), r0(0.5, 0, 0);
  const Vec3 g = gradient_along_move(r0, linear(r0), r1, linear(r1));  // eq. (52) without delta
  EXPECT_NEAR(g.x(), 3.0, 1e-12);
  EXPECT_NEAR(g.y(), 0.0, 1e-12);
}

TEST(GradientEstimate, InThreeDimensionsSolvesInThePlaneOfTheMoves) {
  const auto f = [](const Vec3& r) { return 1.0 * r.x() + 2.0 * r.y() + 3.0 * r.z(); };
  const Vec3 r2(0, 0, 0), r1(1, 0, 0), r0(1, 1, 0);
  const auto g = gradient_from_three(r0, f(r0), r1, f(r1), r2, f(r2), 1e-3);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->x(), 1.0, 1e-12);
  EXPECT_NEAR(g->y(), 2.0, 1e-12);
  EXPECT_NEAR(g->z(), 0.0, 1e-12);  // unobservable from moves in the xy-plane
}

TEST(GradientSeeker, StepsTheLengthDelta1AgainstTheGradientOfThreeReadings) {
  GradientParams p;
  p.step = 0.4;
  GradientSeeker seeker(p, 2, swarm::Rng(7));
  const Vec3 r2(0, 0, 0), r1(0.5, 0.1, 0), r0(0.7, 0.6, 0);
  const std::deque<PointReading> history{{1, r2, linear(r2)}, {2, r1, linear(r1)}, {3, r0, linear(r0)}};
  const Vec3 move = seeker.move(history);
  const Vec3 g(3.0, -2.0, 0.0);
  EXPECT_NEAR((move + 0.4 * g.normalized()).norm(), 0.0, 1e-12);  // eq. (49)
  ASSERT_TRUE(seeker.last_gradient().has_value());
  EXPECT_NEAR((*seeker.last_gradient() - g).norm(), 0.0, 1e-12);
}

TEST(GradientSeeker, ExploresAStepOfLengthDelta1InThePlaneBeforeItHasTwoReadings) {
  GradientParams p;
  p.step = 0.3;
  GradientSeeker seeker(p, 2, swarm::Rng(11));
  const Vec3 move = seeker.move({});
  EXPECT_NEAR(move.norm(), 0.3, 1e-12);
  EXPECT_EQ(move.z(), 0.0);
  EXPECT_FALSE(seeker.last_gradient().has_value());
}
