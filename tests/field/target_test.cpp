// The moving target of bearings-only tracking (Sec. 6.4.1) and the bearings the world hands out
// with each reading (eq. (103)).
#include <gtest/gtest.h>

#include <cmath>

#include "stats.hpp"
#include "swarm/field/target.hpp"
#include "swarm/field/world.hpp"

namespace swarm::field {
namespace {

TEST(MovingTarget, ItsVelocityIsTheNumericalDerivativeOfItsPositionStraightOrTurning) {
  for (const double w : {0.0, 0.3, -1.1}) {
    const MovingTarget m{Vec2(3, 4), Vec2(0.1, -0.05), w};
    for (const double t : {0.0, 1.7, 12.5}) {
      const double h = 1e-5;
      const Vec2 num = (target_state(m, t + h).head<2>() - target_state(m, t - h).head<2>()) / (2 * h);
      EXPECT_NEAR((num - target_state(m, t).tail<2>()).norm(), 0.0, 1e-9) << "w " << w << " t " << t;
      EXPECT_NEAR(target_state(m, t).tail<2>().norm(), m.velocity.norm(), 1e-12);  // a turn keeps the speed
    }
  }
  const MovingTarget still{Vec2(1, 2), Vec2::Zero(), 0.0};
  EXPECT_EQ(target_state(still, 9.0).head<2>(), Vec2(1, 2));
}

TEST(MovingTarget, BearingsAreInTheRightQuadrantAndWrapped) {
  EXPECT_NEAR(bearing_to(Vec2(-1, -1), Vec2::Zero()), -3 * M_PI / 4, 1e-15);  // atan(1) would say pi/4
  EXPECT_NEAR(wrap_pi(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_pi(-M_PI), M_PI, 1e-12);  // (-pi, pi]
  EXPECT_NEAR(wrap_pi(-0.5 - 4 * M_PI), -0.5, 1e-12);
}

WorldSpec tracking_world(double sigma_w) {
  WorldSpec w;
  w.targets = {MovingTarget{Vec2(3, 4), Vec2(0.1, 0.0), 0.0, sigma_w, 0.1}};
  return w;
}

msg::Pose pose_at(msg::AgentId a, msg::Step k, Vec3 r) {
  msg::Pose p;
  p.agent_id = a;
  p.step = k;
  p.position = r;
  return p;
}

TEST(WorldWithATarget, EveryReadingCarriesTheBearingToTheTargetAtItsStep) {
  const World quiet(tracking_world(1e-12), 5);
  const Answer a = quiet.answer(pose_at(1, 10, Vec3(-1, 0, 0)), 0.0);
  ASSERT_EQ(a.reading.bearings.size(), 1u);
  // At step 10 (t = 1 s) the target is at (3.1, 4).
  EXPECT_NEAR(a.reading.bearings[0], std::atan2(4.0, 4.1), 1e-9);
  const auto t = quiet.targets_at(10);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].position.x(), 3.1, 1e-12);
  EXPECT_NEAR(t[0].velocity.x(), 0.1, 1e-12);
  // Without a target: no bearings and no target.
  const World plain(WorldSpec{}, 5);
  EXPECT_TRUE(plain.answer(pose_at(1, 10, Vec3(-1, 0, 0)), 0.0).reading.bearings.empty());
  EXPECT_TRUE(plain.targets_at(10).empty());
}

TEST(WorldWithTargets, EveryReadingCarriesOneBearingPerTargetInTheTargetsOrder) {
  WorldSpec spec = tracking_world(1e-12);
  spec.targets.push_back(MovingTarget{Vec2(-2, -3), Vec2(0.0, 0.2), 0.0, 1e-12, 0.1});
  const World w(spec, 5);
  const Answer a = w.answer(pose_at(1, 10, Vec3(-1, 0, 0)), 0.0);
  ASSERT_EQ(a.reading.bearings.size(), 2u);
  EXPECT_NEAR(a.reading.bearings[0], std::atan2(4.0, 4.1), 1e-9);    // (3.1, 4) at step 10
  EXPECT_NEAR(a.reading.bearings[1], std::atan2(-2.8, -1.0), 1e-9);  // (-2, -2.8)
  const auto t = w.targets_at(10);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].target_id, 1u);
  EXPECT_NEAR(t[1].position.y(), -2.8, 1e-12);
  // The first target's bearing is the one a world with that target alone hands out.
  const World one(tracking_world(0.4), 5),
      two(
          [] {
            WorldSpec s = tracking_world(0.4);
            s.targets.push_back(MovingTarget{Vec2(-2, -3), Vec2(0.0, 0.2), 0.0, 0.4, 0.1});
            return s;
          }(),
          5);
  EXPECT_EQ(one.answer(pose_at(1, 3, Vec3::Zero()), 0.0).reading.bearings[0],
            two.answer(pose_at(1, 3, Vec3::Zero()), 0.0).reading.bearings[0]);
}

TEST(WorldWithATarget, BearingNoiseHasTheConfiguredSpreadAndDependsOnlyOnAgentAndStep) {
  const double sigma = 0.4;
  const World w(tracking_world(sigma), 9);
  std::vector<double> err;
  for (msg::Step k = 0; k < 4000; ++k) {
    const Vec3 at(0, -2, 0);
    const double truth =
        bearing_to(target_state(w.spec().targets[0], 0.1 * static_cast<double>(k)).head<2>(), at.head<2>());
    const Answer a = w.answer(pose_at(2, k, at), 0.0);
    err.push_back(wrap_pi(a.reading.bearings[0] - truth));
    EXPECT_EQ(a.reading.bearings, w.answer(pose_at(2, k, at), 7.0).reading.bearings);  // not the time
  }
  const test::Stats st = test::stats_of(err);
  EXPECT_NEAR(st.mean, 0.0, 4 * sigma / std::sqrt(4000.0));
  EXPECT_NEAR(st.sd, sigma, 0.03);
  EXPECT_NE(w.answer(pose_at(2, 5, Vec3::Zero()), 0.0).reading.bearings,
            w.answer(pose_at(3, 5, Vec3::Zero()), 0.0).reading.bearings);
}

}  // namespace
}  // namespace swarm::field
