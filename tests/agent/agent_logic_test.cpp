// AgentLogic: the individual gradient-seeking agent (eq. (49)-(52)), driven directly.
#include <gtest/gtest.h>

#include <cmath>

#include "swarm/agent/agent.hpp"

using swarm::Vec3;
using namespace swarm;
using namespace swarm::agent;

namespace {
double bowl(const Vec3& r) { return (r.x() - 10) * (r.x() - 10) + 2 * (r.y() - 10) * (r.y() - 10); }

msg::Reading reading_at(const msg::Pose& p, double value) {
  msg::Reading r;
  r.agent_id = p.agent_id;
  r.incarnation = p.incarnation;
  r.step = p.step;
  r.deliver_step = p.step;
  r.position = p.position;
  r.value = value;
  return r;
}

AgentConfig bowl_agent(std::uint64_t seed = 1) {
  AgentConfig c;
  c.id = 4;
  c.start = Vec3(1, 2, 0);
  c.max_step = 0.6;
  c.gradient.step = 0.5;
  c.gradient.perturbation = 0.05;
  c.seed = seed;
  return c;
}
}  // namespace

TEST(AgentLogic, DescendsTheNoiselessBowlToItsMinimum) {
  AgentLogic a(bowl_agent());
  msg::Pose p = a.initial_pose(0);
  for (msg::Step k = 1; k <= 80; ++k) {
    a.on_reading(reading_at(p, bowl(p.position)));
    p = a.act(k, 0.1 * static_cast<double>(k)).pose;
  }
  EXPECT_LT((p.position - Vec3(10, 10, 0)).norm(), 0.6);
}

TEST(AgentLogic, NeverMovesFartherThanItsMaximumStep) {
  AgentConfig c = bowl_agent();
  c.gradient.step = 5.0;
  c.max_step = 0.3;
  AgentLogic a(c);
  msg::Pose p = a.initial_pose(0);
  for (msg::Step k = 1; k <= 20; ++k) {
    a.on_reading(reading_at(p, bowl(p.position)));
    const Vec3 before = p.position;
    p = a.act(k, 0).pose;
    EXPECT_LE((p.position - before).norm(), 0.3 + 1e-12);
  }
}

TEST(AgentLogic, IgnoresReadingsOfOtherAgentsAndOldIncarnations) {
  AgentLogic a(bowl_agent());
  msg::Pose p = a.initial_pose(0);
  msg::Reading other = reading_at(p, 1.0);
  other.agent_id = 9;
  a.on_reading(other);
  msg::Reading stale = reading_at(p, 1.0);
  stale.incarnation = 3;
  a.on_reading(stale);
  EXPECT_TRUE(a.act(1, 0).measurements.empty());
  a.on_reading(reading_at(p, 1.0));
  EXPECT_EQ(a.act(2, 0).measurements.size(), 1u);
}

TEST(AgentLogic, SameSeedSameTrajectoryDifferentSeedDifferentStart) {
  const auto run = [](std::uint64_t seed) {
    AgentLogic a(bowl_agent(seed));
    msg::Pose p = a.initial_pose(0);
    for (msg::Step k = 1; k <= 10; ++k) {
      a.on_reading(reading_at(p, bowl(p.position)));
      p = a.act(k, 0).pose;
    }
    return p.position;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(AgentLogic, UnicycleTurnsAtMostItsTurnRate) {
  AgentConfig c = bowl_agent();
  c.motion = Motion::Unicycle;
  c.max_turn_rate = 0.2;
  AgentLogic a(c);
  msg::Pose p = a.initial_pose(0);
  double heading = p.heading;
  for (msg::Step k = 1; k <= 30; ++k) {
    a.on_reading(reading_at(p, bowl(p.position)));
    p = a.act(k, 0).pose;
    if (k > 1) {
      EXPECT_LE(std::abs(std::remainder(p.heading - heading, 2 * M_PI)), 0.2 + 1e-9);
    }
    heading = p.heading;
  }
}

TEST(AgentLogic, RejectsAnInvalidConfiguration) {
  AgentConfig c = bowl_agent();
  c.max_step = 0;
  EXPECT_THROW(AgentLogic{c}, std::invalid_argument);
  c = bowl_agent();
  c.dims = 4;
  EXPECT_THROW(AgentLogic{c}, std::invalid_argument);
}
