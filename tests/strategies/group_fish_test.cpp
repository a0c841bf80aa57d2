// GroupEstimator (eq. (53) with the Ch. IV filters and the Jacobi formation) and the fish-school
// controllers (eq. (54)-(90)).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swarm/core/random.hpp"
#include "swarm/field/world.hpp"
#include "swarm/strategies/fish.hpp"
#include "swarm/strategies/group_estimator.hpp"

namespace swarm::strategies {
namespace {

double bowl(const Vec3& r) { return std::pow(r.x() - 10, 2) + 2 * std::pow(r.y() - 10, 2); }

// Members read a noisy bowl at their positions and then move onto their targets.
struct GroupRun {
  std::vector<Vec3> r;
  Rng rng{42};
  std::vector<msg::Measurement> read(msg::Step k) {
    std::vector<msg::Measurement> ms;
    for (std::size_t i = 0; i < r.size(); ++i) {
      msg::Measurement m;
      m.agent_id = static_cast<msg::AgentId>(i + 1);
      m.step = k;
      m.position = r[i];
      m.value = bowl(r[i]) * (1 + 0.05 * rng.uniform(-1, 1));
      ms.push_back(m);
    }
    return ms;
  }
  void move(const msg::GroupEstimate& e) {
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = *GroupEstimator::target_of(e, static_cast<msg::AgentId>(i + 1));
  }
};

GroupEstimatorParams params(FilterKind f) {
  GroupEstimatorParams p;
  p.filter = f;
  p.w = 25;
  p.v = 1;
  p.p0 = 100;
  p.radius = 1.0;
  p.step = 0.2;
  p.gamma = 30;  // S_k > 0 needs 1/gamma^2 < 1/P0 + N/W
  return p;
}

void expect_same(const msg::GroupEstimate& a, const msg::GroupEstimate& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.state, b.state);  // bit-identical
  EXPECT_EQ(a.covariance, b.covariance);
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    EXPECT_EQ(a.targets[i].agent_id, b.targets[i].agent_id);
    EXPECT_EQ(a.targets[i].position, b.targets[i].position);
  }
}

class GroupEstimatorTakeover : public ::testing::TestWithParam<FilterKind> {};

TEST_P(GroupEstimatorTakeover, AMemberImportingThePublishedEstimateContinuesWithIdenticalResults) {
  const auto p = params(GetParam());
  GroupRun run;
  run.r = {Vec3(0, 0, 0), Vec3(1, 0.2, 0), Vec3(0.3, 1.1, 0)};
  GroupEstimator original(p, 7, {1, 2, 3}, 1);
  for (msg::Step k = 1; k <= 15; ++k) run.move(*original.step(k, run.read(k)));
  // Member 1 dies; member 2 imports the last published estimate.
  auto taken = GroupEstimator::import_state(p, original.export_state(), 2);
  ASSERT_TRUE(taken) << taken.error().message;
  GroupRun copy = run;  // same positions and the same noise stream from here on
  GroupEstimator& successor = taken.value();
  for (msg::Step k = 16; k <= 40; ++k) {
    const auto a = original.step(k, run.read(k));
    const auto b = successor.step(k, copy.read(k));
    ASSERT_TRUE(a && b);
    expect_same(*a, *b);
    EXPECT_EQ(b->estimator_id, 2u);
    run.move(*a);
    copy.move(*b);
  }
}

INSTANTIATE_TEST_SUITE_P(Filters, GroupEstimatorTakeover, ::testing::Values(FilterKind::Kalman, FilterKind::Hinf),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(GroupEstimator, ImportRefusesAnEstimateOfTheOtherFilter) {
  GroupRun run;
  run.r = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  GroupEstimator g(params(FilterKind::Kalman), 1, {1, 2, 3}, 1);
  ASSERT_TRUE(g.step(1, run.read(1)));
  EXPECT_FALSE(GroupEstimator::import_state(params(FilterKind::Hinf), g.export_state(), 2));
}

TEST(GroupEstimator, TargetsAreARegularPolygonOfRadiusAAroundTheCentreMovedDelta1AgainstTheGradient) {
  GroupRun run;
  run.r = {Vec3(0, 0, 0), Vec3(1, 0.2, 0), Vec3(0.3, 1.1, 0)};
  GroupEstimator g(params(FilterKind::Kalman), 1, {1, 2, 3}, 1);
  const auto e = g.step(1, run.read(1));
  ASSERT_TRUE(e);
  Vec3 c = Vec3::Zero();
  for (const auto& t : e->targets) c += t.position / 3.0;
  const Vec3 expected = e->center - 0.2 * e->gradient / e->gradient.norm();  // eq. (53)
  EXPECT_NEAR((c - expected).norm(), 0.0, 1e-9);
  for (const auto& t : e->targets) EXPECT_NEAR((t.position - c).norm(), 1.0, 1e-9);
  EXPECT_NEAR((e->targets[0].position - e->targets[1].position).norm(), std::sqrt(3.0), 1e-9);
}

TEST(GroupEstimator, TheCentreDescendsTheNoisyBowlToItsMinimum) {
  GroupRun run;
  run.r = {Vec3(0, 0, 0), Vec3(1, 0.2, 0), Vec3(0.3, 1.1, 0)};
  GroupEstimator g(params(FilterKind::Hinf), 1, {1, 2, 3}, 1);
  double d = 1e9;
  for (msg::Step k = 1; k <= 150 && d > 0.5; ++k) {
    const auto e = g.step(k, run.read(k));
    ASSERT_TRUE(e);
    run.move(*e);
    d = (e->center - Vec3(10, 10, 0)).norm();
  }
  EXPECT_LT(d, 0.5);
}

TEST(GroupEstimator, AMissingMembersMeasurementIsNotObservable) {
  GroupRun run;
  run.r = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  GroupEstimator g(params(FilterKind::Kalman), 1, {1, 2, 3}, 1);
  auto ms = run.read(1);
  ms.pop_back();
  const auto e = g.step(1, ms);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ErrorCode::NotObservable);
}

TEST(GroupEstimator, PredictedReadingIsEq100) {
  msg::GroupEstimate e;
  e.center = Vec3(1, 2, 0);
  e.value = 10;
  e.gradient = Vec3(2, -1, 0);
  EXPECT_DOUBLE_EQ(GroupEstimator::predicted_reading(e, Vec3(2, 4, 0)), 10 + 2 - 2);
}

// Two fish in the light field: the pair converges to the bulb and holds its distance a.
TEST(FishPair, KeepsItsDistanceWithinTwoPercentWhileSeekingTheLight) {
  field::WorldSpec spec;
  spec.field = field::default_field_spec(field::FieldKind::light);
  spec.noise.kind = field::NoiseSpec::Kind::RelativePercent;
  spec.noise.percent = 5;
  const field::World w(spec, 3);
  FishParams p;
  p.k = 1e-4;
  p.c = 0.03;
  p.kp = 2.0;
  p.spacing = 0.2;
  p.epsilon1 = 0.08;
  FishController a(p, 0, 2), b(p, 1, 2);
  std::vector<Vec3> r = {Vec3(1.25, 0.4, 0), Vec3(1.5, 0.4, 0)};  // 0.25 apart to start
  double worst = 0;
  bool circular = false;
  for (int k = 1; k <= 300; ++k) {
    auto y = [&](int i) {
      msg::Pose pose;
      pose.agent_id = i + 1;
      pose.step = k;
      pose.position = r[i];
      return w.answer(pose, 0).reading.value;
    };
    const Vec3 va = a.step(y(0), r[0], FishNeighbours{std::nullopt, r[1]});
    const Vec3 vb = b.step(y(1), r[1], FishNeighbours{r[0], std::nullopt});
    r[0] += 0.1 * va;
    r[1] += 0.1 * vb;
    if (k > 30) worst = std::max(worst, std::abs((r[1] - r[0]).norm() - 0.2));
    circular = circular || a.motion() == FishMotion::Circular;
  }
  EXPECT_LT(worst, 0.004);
  (void)circular;
  EXPECT_LT(w.distance_to_source(0.5 * (r[0] + r[1])), 0.25);
}

TEST(FishPair, OnlyTheLeftAgentTurnsToCircularMotionBelowEpsilon1) {
  FishParams p;
  p.k = 1e-3;
  p.c = 0.0;
  p.epsilon1 = 0.5;  // speed k y < 0.5 <=> y < 500
  FishController left(p, 0, 2), right(p, 1, 2);
  const Vec3 l(0, 0, 0), r(0.2, 0, 0);
  const Vec3 v1 = left.step(100, l, FishNeighbours{std::nullopt, r});
  const Vec3 v2 = right.step(100, r, FishNeighbours{l, std::nullopt});
  EXPECT_EQ(left.motion(), FishMotion::Circular);
  EXPECT_EQ(right.motion(), FishMotion::Forward);
  EXPECT_NEAR(v1.y(), -0.1, 1e-12);  // phi_1 = theta + 3 pi / 2
  EXPECT_NEAR(v2.y(), 0.1, 1e-12);   // phi_2 = theta + pi / 2
}

TEST(FishSchool, ParallelTermsCancelSoTheCentreMovesWithTheMeanReading) {
  // eq. (83)-(84): the parallel velocities sum to zero for any line; the centre moves at
  // (k mean(y) + C) q_perp.
  FishParams p;
  p.design = FishDesign::NonRigid;
  p.k = 0.01;
  p.c = 0.1;
  p.spacing = 0.5;
  const std::vector<Vec3> r = {Vec3(0, 0, 0), Vec3(0.7, 0, 0), Vec3(1.1, 0, 0), Vec3(1.5, 0, 0)};
  const std::vector<double> y = {10, 20, 30, 40};
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    FishController c(p, i, 4);
    FishNeighbours nb;
    if (i > 0) nb.left = r[i - 1];
    if (i < 3) nb.right = r[i + 1];
    sum += c.step(y[i], r[i], nb);
  }
  EXPECT_NEAR(sum.x() / 4, 0.0, 1e-12);
  EXPECT_NEAR(sum.y() / 4, 0.01 * 25 + 0.1, 1e-12);
}

TEST(FishSchool, RigidFeedbackPullsAnAgentBackOntoTheLine) {
  FishParams p;
  p.design = FishDesign::Rigid;
  p.k = 0.0;
  p.c = 0.0;
  p.kd = 1.0;
  FishController c(p, 1, 3);
  // The middle agent is 0.3 ahead of its neighbours: eq. (85) slows it by k_d * 2 * 0.3.
  const Vec3 v = c.step(0, Vec3(0.2, 0.3, 0), FishNeighbours{Vec3(0, 0, 0), Vec3(0.4, 0, 0)});
  EXPECT_NEAR(v.y(), -0.6, 1e-12);
}

}  // namespace
}  // namespace swarm::strategies
