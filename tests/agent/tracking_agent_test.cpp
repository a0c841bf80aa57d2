// The tracking agent (Sec. 6.4) at the edges of a distributed run: whose bearing a step waits for
// when peers have not been seen yet, or have gone.
#include <gtest/gtest.h>

#include <set>

#include "swarm/agent/agent.hpp"
#include "swarm/agent/from_scenario.hpp"
#include "swarm/scenario/scenario.hpp"

using namespace swarm;
using namespace swarm::agent;

namespace {

constexpr const char* kScenario = R"(
name: pairs
seed: 4
field: {kind: bowl}
agents: {count: 4, positions: [[-1.5, 0], [-0.5, 0], [1.5, 0], [2.5, 0]], max_step: 0.05}
strategy: {type: track_bearing, target: {position: [3, 4], velocity: [0.1, 0]}, group_size: 2, merge: true}
)";

msg::Reading bearing_reading(msg::AgentId a, msg::Step k, const Vec3& at, double theta) {
  msg::Reading r;
  r.agent_id = a;
  r.step = k;
  r.deliver_step = k;
  r.position = at;
  r.bearings = {theta};
  return r;
}

msg::Measurement bearing_of(msg::AgentId a, msg::Step k, double theta) {
  msg::Measurement m;
  m.agent_id = a;
  m.step = k;
  m.group_id = a / 2 + 1;
  m.bearings = {theta};
  m.value = theta;
  return m;
}

// What the group-formation service says once it has committed agent 0's pair.
Membership pair_of_0_and_1() {
  Membership m;
  m.role = Membership::Role::Member;
  m.group_id = 7;
  m.members = {0, 1};
  m.estimator = 0;
  m.n_min = 2;
  return m;
}

struct Agent0 {
  AgentLogic logic;
  explicit Agent0(bool paired = true) : logic(config_from_scenario(scenario::parse_scenario(kScenario, "pairs"), 0)) {
    logic.on_reading(bearing_reading(0, 0, logic.pose().position, 1.0));
    if (paired) logic.on_membership(pair_of_0_and_1());
  }
};

void pose_of(AgentLogic& logic, std::initializer_list<msg::AgentId> ids, msg::Step k = 0, msg::GroupId gid = 0) {
  for (msg::AgentId id : ids) {
    msg::Pose q;
    q.agent_id = id;
    q.step = k;
    q.group_id = gid;
    logic.on_peer_pose(q);
  }
}

TEST(TrackingAgent, AtTheStartItWaitsForTeammatesItHasNotSeenYet) {
  // The world starts step 1 once every agent has posed; a peer's pose may still be on its way to
  // us. Stepping the team without its bearing would give this agent a team unlike the others'.
  Agent0 a;
  a.logic.set_live_peers({1, 2});  // agent 3 not seen yet
  Progress p = a.logic.advance(1, 0.1, false);
  // The gate first waits for the live peers' poses of step 0.
  for (msg::AgentId id : {1u, 2u}) {
    msg::Pose q;
    q.agent_id = id;
    a.logic.on_peer_pose(q);
  }
  p = a.logic.advance(1, 0.1, false);
  ASSERT_FALSE(p.done);
  ASSERT_EQ(p.out.measurements.size(), 1u) << "its own bearing of step 0 goes out first";
  EXPECT_EQ(p.out.measurements[0].bearings, std::vector<double>{1.0});
  for (msg::AgentId id : {1u, 2u}) a.logic.on_peer_measurement(bearing_of(id, 0, 1.1));
  p = a.logic.advance(1, 0.1, false);
  EXPECT_FALSE(p.done);
  EXPECT_NE(p.waiting_for.find("agent 3"), std::string::npos) << p.waiting_for;
  a.logic.on_peer_measurement(bearing_of(3, 0, 1.2));
  p = a.logic.advance(1, 0.1, false);
  EXPECT_TRUE(p.done) << p.waiting_for;
  ASSERT_EQ(p.out.estimates.size(), 1u) << "agent 0, its pair's lowest member, publishes the pair's estimate";
  EXPECT_EQ(p.out.estimates[0].group_id, 1u);
  EXPECT_EQ(p.out.estimates[0].state.size(), 4u);
}

// The driver tells the logic of its peers one at a time (add_live_peer, remove_live_peer): a step
// then waits for exactly what it waits for when the logic is given the whole set each time.
TEST(TrackingAgent, PeersAddedAndRemovedOneByOneAreWaitedForAsTheWholeSetIs) {
  Agent0 one_by_one, whole_set;
  for (msg::AgentId id : {1u, 2u, 3u}) one_by_one.logic.add_live_peer(id);
  whole_set.logic.set_live_peers({1, 2, 3});
  const auto both = [&](msg::Step k) {
    const Progress a = one_by_one.logic.advance(k, 0.1 * static_cast<double>(k), false);
    const Progress b = whole_set.logic.advance(k, 0.1 * static_cast<double>(k), false);
    EXPECT_EQ(a.done, b.done);
    EXPECT_EQ(a.waiting_for, b.waiting_for);
    return a;
  };
  Progress p = both(1);
  EXPECT_FALSE(p.done);
  EXPECT_NE(p.waiting_for.find("agent 1"), std::string::npos) << p.waiting_for;
  // Agent 3 goes; 1 and 2 pose step 0: neither waits for agent 3's pose.
  one_by_one.logic.remove_live_peer(3);
  whole_set.logic.set_live_peers({1, 2});
  pose_of(one_by_one.logic, {1, 2});
  pose_of(whole_set.logic, {1, 2});
  p = both(1);
  EXPECT_EQ(p.waiting_for.find("pose of step 0 of agent 3"), std::string::npos) << p.waiting_for;
  // Agent 2 goes and comes back (a new incarnation): both wait for its measurement again.
  one_by_one.logic.remove_live_peer(2);
  one_by_one.logic.add_live_peer(2);
  whole_set.logic.set_live_peers({1});
  whole_set.logic.set_live_peers({1, 2});
  for (msg::AgentId id : {1u, 2u}) {
    one_by_one.logic.on_peer_measurement(bearing_of(id, 0, 1.1));
    whole_set.logic.on_peer_measurement(bearing_of(id, 0, 1.1));
  }
  p = both(1);
  // Removing a peer that is not live changes nothing.
  one_by_one.logic.remove_live_peer(7);
  p = both(1);
}

TEST(TrackingAgent, ATeammateNeverSeenEvenByAForcedStepIsNotWaitedForAgain) {
  // A peer that never started: the shell forces the step it blocks (after half the step
  // timeout); from then on the agent no longer waits for it, rather than forcing every step.
  Agent0 a;
  a.logic.set_live_peers({1, 2});
  for (msg::AgentId id : {1u, 2u}) {
    msg::Pose q;
    q.agent_id = id;
    a.logic.on_peer_pose(q);
  }
  Progress p = a.logic.advance(1, 0.1, false);
  for (msg::AgentId id : {1u, 2u}) a.logic.on_peer_measurement(bearing_of(id, 0, 1.1));
  p = a.logic.advance(1, 0.1, false);
  ASSERT_FALSE(p.done) << "agent 3, never seen, is waited for";
  p = a.logic.advance(1, 0.1, true);  // the shell forces the step
  ASSERT_TRUE(p.done);
  for (msg::AgentId id : {1u, 2u}) {
    msg::Pose q;
    q.agent_id = id;
    q.step = 1;
    a.logic.on_peer_pose(q);
  }
  a.logic.on_reading(bearing_reading(0, 1, a.logic.pose().position, 1.0));
  p = a.logic.advance(2, 0.2, false);
  for (msg::AgentId id : {1u, 2u}) a.logic.on_peer_measurement(bearing_of(id, 1, 1.1));
  p = a.logic.advance(2, 0.2, false);
  EXPECT_TRUE(p.done) << "still waiting for " << p.waiting_for;
}

TEST(TrackingAgent, ItStopsWaitingForATeammateThatIsGone) {
  Agent0 a;
  a.logic.set_live_peers({1, 2, 3});
  for (msg::AgentId id : {1u, 2u, 3u}) {
    msg::Pose q;
    q.agent_id = id;
    a.logic.on_peer_pose(q);
  }
  a.logic.set_live_peers({1, 2});  // agent 3 died
  Progress p = a.logic.advance(1, 0.1, false);
  for (msg::AgentId id : {1u, 2u}) a.logic.on_peer_measurement(bearing_of(id, 0, 1.1));
  p = a.logic.advance(1, 0.1, false);
  EXPECT_TRUE(p.done) << "waiting for " << p.waiting_for;
}

TEST(TrackingAgent, ThePairsLowestMemberAsksTheGroupFormationServiceForItsPartnerAndBothWaitForTheCommit) {
  // Alg. 6.4.1 starts with pairs, and the pairs are the service's groups: agent 0 asks for agent
  // 1 (its preferred candidate); neither steps the team until the service has committed the pair.
  Agent0 a(false);
  a.logic.set_live_peers({1, 2, 3});
  pose_of(a.logic, {1, 2, 3});
  Progress p = a.logic.advance(1, 0.1, false);
  for (msg::AgentId id : {1u, 2u, 3u}) a.logic.on_peer_measurement(bearing_of(id, 0, 1.1));
  p = a.logic.advance(1, 0.1, false);
  ASSERT_FALSE(p.done);
  ASSERT_TRUE(p.out.help.has_value()) << "the lowest member asks";
  EXPECT_EQ(p.out.help->n_min, 2u);
  EXPECT_EQ(p.out.help->candidates, std::vector<msg::AgentId>{1});
  EXPECT_NE(p.waiting_for.find("commit the tracking group {0, 1}"), std::string::npos) << p.waiting_for;
  Membership requesting;
  requesting.role = Membership::Role::Requesting;
  a.logic.on_membership(requesting);
  p = a.logic.advance(1, 0.1, false);
  EXPECT_FALSE(p.done);
  EXPECT_FALSE(p.out.help.has_value()) << "asked once";
  a.logic.on_membership(pair_of_0_and_1());
  p = a.logic.advance(1, 0.1, false);
  EXPECT_TRUE(p.done) << p.waiting_for;
  EXPECT_EQ(p.out.estimates.size(), 1u);

  // Its partner does not ask: it waits to be recruited.
  AgentLogic b(config_from_scenario(scenario::parse_scenario(kScenario, "pairs"), 1));
  b.on_reading(bearing_reading(1, 0, b.pose().position, 1.1));
  b.set_live_peers({0, 2, 3});
  pose_of(b, {0, 2, 3});
  p = b.advance(1, 0.1, false);
  for (msg::AgentId id : {0u, 2u, 3u}) b.on_peer_measurement(bearing_of(id, 0, 1.0));
  p = b.advance(1, 0.1, false);
  EXPECT_FALSE(p.done);
  EXPECT_FALSE(p.out.help.has_value());
  // A forced step goes on with the team's pair (the service's commit comes later).
  p = b.advance(1, 0.1, true);
  EXPECT_TRUE(p.done);
}

}  // namespace
