// The agent's step driver in lock-step, fed by hand: the inputs a shell gives it in an order that
// DDS can produce and the in-memory bus does not.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "swarm/agent/from_scenario.hpp"
#include "swarm/driver/agent_driver.hpp"
#include "swarm/scenario/scenario.hpp"

using namespace swarm;

namespace {

scenario::Scenario shipped(const std::string& name) {
  return scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// Records what the driver publishes; no group-formation service.
struct Port : driver::AgentPort {
  std::vector<msg::Pose> poses;
  agent::Membership m;
  void publish_pose(const msg::Pose& p) override { poses.push_back(p); }
  void publish_measurement(const msg::Measurement&) override {}
  void publish_estimate(const msg::GroupEstimate&) override {}
  void publish_switch(const msg::SwitchRequest&) override {}
  void publish_event(const msg::Event&) override {}
  void request_help(const agent::HelpRequest&) override {}
  void dissolve(const std::string&) override {}
  void request_merge(const agent::MergeRequest&) override {}
  const agent::Membership& membership() override { return m; }
  msg::GroupId group_id() override { return 0; }
};

msg::Reading reply_to(const msg::Pose& p) {
  msg::Reading r;
  r.agent_id = p.agent_id;
  r.incarnation = p.incarnation;
  r.step = p.step;
  r.deliver_step = p.step;
  r.position = p.position;
  r.value = 2500.0;
  return r;
}

msg::Pose pose_of(msg::AgentId id, msg::Step step, double x) {
  msg::Pose p;
  p.agent_id = id;
  p.step = step;
  p.position = Vec3(x, 0.4, 0.0);
  p.mode = msg::Mode::Individual;
  return p;
}

// Agent 1 of the fish-school pair (its motion uses agent 0's position), started: its start pose
// answered, the world's clock at step 1 with `live` live agents.
struct PairAgent {
  scenario::Scenario s = shipped("thesis-5.4-pair");
  Port port;
  driver::AgentDriver d{agent::config_from_scenario(s, 1), driver::AgentDriverConfig{true, s.clock.dt, 5.0}, port};
  explicit PairAgent(std::uint32_t live) {
    d.start(0.0);
    d.on_reading(reply_to(port.poses.back()));
    d.on_clock(1, false, "", live);
  }
};

}  // namespace

// Discovery is not symmetric: agent 1's reader may match agent 0's pose writer before that
// writer has matched agent 1's reader, so the world (which has both start poses) can announce
// step 1 before agent 0's start pose reaches agent 1. Agent 1 must not step without it: it would
// move as if it had no neighbour, and the run would differ from the in-process one.
TEST(AgentDriverLockStep, AStepWaitsForTheFirstPoseOfEveryAgentTheWorldCountsLive) {
  PairAgent a(2);
  EXPECT_FALSE(a.d.poll(0.1));
  EXPECT_EQ(a.d.acted(), 0u);
  EXPECT_NE(a.d.waiting_for().find("not yet heard: 0"), std::string::npos) << a.d.waiting_for();
  a.d.on_peer_pose(pose_of(0, 0, 1.3));
  EXPECT_TRUE(a.d.poll(0.2));
  EXPECT_EQ(a.d.acted(), 1u);
}

// The step acted once the peer's pose came is the step of an agent that had it all along.
TEST(AgentDriverLockStep, AStepActedAfterTheLatePoseEqualsOneActedWithItInFromTheStart) {
  PairAgent late(2), early(2);
  early.d.on_peer_pose(pose_of(0, 0, 1.3));
  ASSERT_TRUE(early.d.poll(0.1));
  late.d.poll(0.1);
  late.d.on_peer_pose(pose_of(0, 0, 1.3));
  ASSERT_TRUE(late.d.poll(0.2));
  ASSERT_EQ(late.port.poses.size(), early.port.poses.size());
  EXPECT_EQ(late.port.poses.back().position, early.port.poses.back().position);
}

// A world that started without agent 0 (it never appeared within the start timeout) counts one
// live agent: agent 1 steps alone, without waiting.
TEST(AgentDriverLockStep, AnAgentTheWorldDoesNotCountIsNotWaitedFor) {
  PairAgent a(1);
  EXPECT_TRUE(a.d.poll(0.1));
  EXPECT_EQ(a.d.acted(), 1u);
}

// A peer that died after it was heard is not waited for as an unseen one (its step timeout and
// the pose-instance liveliness decide, as before).
TEST(AgentDriverLockStep, APeerThatWasHeardAndIsGoneIsNotWaitedForAsUnseen) {
  PairAgent a(2);
  a.d.on_peer_pose(pose_of(0, 0, 1.3));
  a.d.on_peer_gone(0);
  EXPECT_TRUE(a.d.poll(0.1));
  EXPECT_EQ(a.d.acted(), 1u);
}

// The wait is bounded like any other: after half of clock.step_timeout_s the step is forced.
TEST(AgentDriverLockStep, AnUnseenPeerIsWaitedForAtMostHalfTheStepTimeout) {
  PairAgent a(2);
  EXPECT_FALSE(a.d.poll(0.1));
  EXPECT_FALSE(a.d.poll(2.0));
  EXPECT_TRUE(a.d.poll(2.7));
  EXPECT_EQ(a.d.acted(), 1u);
  EXPECT_EQ(a.d.forced_steps(), 1u);
}
