// When an agent's pose also goes out as presence (groups::PresenceSchedule): the low-rate copy
// that gradient agents' group services pick candidates from.
#include <gtest/gtest.h>

#include <vector>

#include "swarm/groups/group_member.hpp"
#include "swarm/groups/presence.hpp"

using namespace swarm;
using groups::PresenceSchedule;

namespace {
msg::Pose pose(msg::Step step, msg::Mode mode = msg::Mode::Individual, msg::GroupId group = 0,
               std::uint32_t incarnation = 0) {
  msg::Pose p;
  p.agent_id = 4;
  p.incarnation = incarnation;
  p.step = step;
  p.mode = mode;
  p.group_id = group;
  return p;
}

// The steps of 0..last (one step every dt seconds) whose pose went out as presence.
std::vector<msg::Step> published(PresenceSchedule& s, msg::Step last, double dt) {
  std::vector<msg::Step> out;
  for (msg::Step k = 0; k <= last; ++k)
    if (s.due(pose(k), static_cast<double>(k) * dt)) out.push_back(k);
  return out;
}
}  // namespace

TEST(Presence, AFastRunPublishesEveryFifthStepFromTheFirst) {
  PresenceSchedule s;
  EXPECT_EQ(published(s, 12, 0.001), (std::vector<msg::Step>{0, 5, 10}));
}

TEST(Presence, ASlowRunPublishesAtLeastTwiceASecondSoThatPeersNeverSeeAStalePosition) {
  PresenceSchedule s;
  // 4 Hz: every other step (0.5 s), besides every fifth.
  EXPECT_EQ(published(s, 10, 0.25), (std::vector<msg::Step>{0, 2, 4, 5, 7, 9, 10}));
  PresenceSchedule one_hz;
  EXPECT_EQ(published(one_hz, 3, 1.0), (std::vector<msg::Step>{0, 1, 2, 3}));
  // A peer's position is used to pick candidates only while it is fresher than pose_stale_s.
  EXPECT_LT(PresenceSchedule::kMaxGapS, groups::Config{}.pose_stale_s);
}

TEST(Presence, JoiningAGroupOrChangingModeIsPublishedAtOnce) {
  PresenceSchedule s;
  ASSERT_TRUE(s.due(pose(0), 0.0));
  EXPECT_FALSE(s.due(pose(1), 0.01));
  EXPECT_TRUE(s.due(pose(2, msg::Mode::Individual, 77), 0.02)) << "joined group 77";
  EXPECT_FALSE(s.due(pose(3, msg::Mode::Individual, 77), 0.03));
  EXPECT_TRUE(s.due(pose(4, msg::Mode::Requesting, 77), 0.04)) << "asks for help";
  EXPECT_TRUE(s.due(pose(6, msg::Mode::Requesting, 0), 0.06)) << "left the group";
}

TEST(Presence, ARestartedAgentIsPublishedAtOnce) {
  PresenceSchedule s;
  ASSERT_TRUE(s.due(pose(3), 0.0));
  EXPECT_FALSE(s.due(pose(4), 0.01));
  EXPECT_TRUE(s.due(pose(1, msg::Mode::Individual, 0, 1), 0.02)) << "incarnation 1";
}
