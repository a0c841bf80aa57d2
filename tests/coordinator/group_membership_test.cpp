// Membership under faults: crashes, pauses, restarts, liveliness reports; dissolve and merge.
#include <gtest/gtest.h>

#include "helpers.hpp"

namespace swarm::groups::testing {
namespace {

std::vector<Vec3> grid12() {
  std::vector<Vec3> pos;
  for (int i = 0; i < 12; ++i) pos.emplace_back(i % 4, i / 4, 0.0);
  return pos;
}

const GroupMember& at(SimNet& s, msg::AgentId a) { return *s.agent(a); }

TEST(GroupMembership, ACrashedMemberIsReplacedAndTheGroupAnnouncesIt) {
  CheckedSim s(grid12());
  s->run_for(1.0);
  s->request_help(6, 3);
  s->run_for(1.0);
  auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  const auto gid = groups.begin()->first;
  const auto before = groups.begin()->second;
  const msg::AgentId victim = before.back() == 6 ? before.front() : before.back();
  s->crash(victim);
  s->run_for(3.0);
  EXPECT_EQ(s.violation, "");
  groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups.begin()->first, gid);  // same group, new epoch
  EXPECT_EQ(groups.begin()->second.size(), 3u);
  EXPECT_FALSE(std::count(groups.begin()->second.begin(), groups.begin()->second.end(), victim));
  EXPECT_FALSE(announcements_with(s.sim, "recruiting").empty());
  EXPECT_FALSE(announcements_with(s.sim, "recruited").empty());
  EXPECT_EQ(s->convergence_violation(), "");
}

TEST(GroupMembership, TheGroupContinuesAtTheObservableMinimumWhenNobodyIsFree) {
  CheckedSim s(line(4));
  s->run_for(1.0);
  s->request_help(1, 4);
  s->run_for(1.0);
  ASSERT_EQ(groups_of(s.sim).begin()->second.size(), 4u);
  s->crash(4);
  s->run_for(2.0);
  EXPECT_EQ(s.violation, "");
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups.begin()->second, (std::vector<msg::AgentId>{1, 2, 3}));
  EXPECT_FALSE(announcements_with(s.sim, "continued").empty());
}

TEST(GroupMembership, TheGroupDissolvesBelowTheObservableMinimumWithNothingToRecruit) {
  CheckedSim s(line(3));
  s->run_for(1.0);
  s->request_help(1, 3);
  s->run_for(1.0);
  ASSERT_EQ(groups_of(s.sim).size(), 1u);
  s->crash(3);
  s->run_for(4.0);
  EXPECT_EQ(s.violation, "");
  EXPECT_TRUE(groups_of(s.sim).empty());
  const auto d = announcements_with(s.sim, "dissolved");
  ASSERT_FALSE(d.empty());
  EXPECT_TRUE(d.back().dissolved);
  EXPECT_NE(d.back().reason.find("observable minimum"), std::string::npos);
}

TEST(GroupMembership, TheEstimatorIsTheLowestIdAndMovesWhenItCrashes) {
  CheckedSim s(line(6));
  s->run_for(1.0);
  s->request_help(2, 3);
  s->run_for(1.0);
  auto g = at(s.sim, 2).group();
  ASSERT_TRUE(g);
  const msg::AgentId lowest = g->members.front();
  for (auto a : g->members) EXPECT_EQ(at(s.sim, a).group()->estimator, lowest);
  s->crash(lowest);
  s->run_for(2.0);
  EXPECT_EQ(s.violation, "");
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  const auto& members = groups.begin()->second;
  for (auto a : members) EXPECT_EQ(at(s.sim, a).group()->estimator, members.front());
  EXPECT_NE(members.front(), lowest);
  EXPECT_FALSE(announcements_with(s.sim, "estimator_moved").empty());
}

TEST(GroupMembership, APeerLostReportRemovesTheMemberAtOnce) {
  CheckedSim s(line(6));
  s->run_for(1.0);
  s->request_help(1, 3);
  s->run_for(1.0);
  s->crash(3);
  s->report_lost(3);
  s->run_for(0.05);  // well inside the lease
  EXPECT_FALSE(at(s.sim, 1).counts(3, s->now()));
  s->run_for(2.0);
  EXPECT_EQ(s.violation, "");
  EXPECT_EQ(groups_of(s.sim).begin()->second.size(), 3u);
}

TEST(GroupMembership, APausedMemberIsRemovedAndComesBackFree) {
  CheckedSim s(line(6));
  s->run_for(1.0);
  s->request_help(1, 3);
  s->run_for(1.0);
  ASSERT_EQ(at(s.sim, 3).role(), Role::Member);
  const auto gid = at(s.sim, 3).group()->group_id;
  s->pause(3);
  s->run_for(2.0);  // > lease: the group replaces it
  EXPECT_FALSE(at(s.sim, 1).counts(3, s->now()));
  s->resume(3);
  EXPECT_NE(at(s.sim, 3).role(), Role::Member);  // learns at once that it is out
  s->run_for(2.0);
  EXPECT_EQ(s.violation, "");
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups.begin()->first, gid);
  EXPECT_FALSE(std::count(groups.begin()->second.begin(), groups.begin()->second.end(), 3u));
  EXPECT_EQ(at(s.sim, 3).role(), Role::Free);
  EXPECT_EQ(s->convergence_violation(), "");
}

TEST(GroupMembership, AShortPauseDoesNotRemoveAMember) {
  CheckedSim s(line(6));
  s->run_for(1.0);
  s->request_help(1, 3);
  s->run_for(1.0);
  const auto before = groups_of(s.sim);
  s->pause(2);
  s->run_for(0.2);
  s->resume(2);
  s->run_for(1.0);
  EXPECT_EQ(groups_of(s.sim), before);
}

TEST(GroupMembership, ARestartedMemberComesBackAsAFreeAgent) {
  CheckedSim s(line(6));
  s->run_for(1.0);
  s->request_help(1, 3);
  s->run_for(1.0);
  s->crash(2);
  s->run_for(0.1);
  s->restart(2);  // new incarnation, inside the old lease
  EXPECT_EQ(at(s.sim, 2).role(), Role::Free);
  s->run_for(3.0);
  EXPECT_EQ(s.violation, "");
  EXPECT_EQ(s->convergence_violation(), "");
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups.begin()->second.size(), 3u);
}

TEST(GroupLifecycle, DissolveOnSwitchBackFreesEveryMember) {
  CheckedSim s(line(6));
  s->run_for(1.0);
  s->request_help(1, 4);
  s->run_for(1.0);
  ASSERT_EQ(groups_of(s.sim).size(), 1u);
  s->dissolve(3, "SNR rose by mu (Alg. 6.2.1)");
  s->run_for(1.0);
  EXPECT_EQ(s.violation, "");
  EXPECT_TRUE(groups_of(s.sim).empty());
  const auto d = announcements_with(s.sim, "dissolved");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_TRUE(d[0].dissolved);
  // Free again: a new request succeeds (after the members' grants have expired).
  s->request_help(6, 3);
  s->run_for(3.0);
  EXPECT_TRUE(s->requests().back().committed) << s->requests().back().reason;
}

TEST(GroupLifecycle, DissolveReachesEveryMemberDespiteLoss) {
  NetConfig net;
  net.loss = 0.3;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    CheckedSim s(line(6), net, {}, seed);
    s->run_for(1.0);
    s->request_help(1, 4);
    s->run_for(3.0);
    if (groups_of(s.sim).empty()) continue;
    const auto members = groups_of(s.sim).begin()->second;
    s->dissolve(members.front());
    s->run_for(2.0);
    EXPECT_EQ(s.violation, "") << "seed " << seed;
    EXPECT_TRUE(groups_of(s.sim).empty()) << "seed " << seed;
  }
}

TEST(GroupLifecycle, TwoGroupsMergeIntoOneLargerGroup) {
  std::vector<Vec3> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}};
  CheckedSim s(pos);
  s->run_for(1.0);
  s->request_help(1, 3);
  s->request_help(4, 3);
  s->run_for(2.0);
  auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 2u);
  const auto g4 = at(s.sim, 4).group();
  ASSERT_TRUE(g4);
  const auto g1 = at(s.sim, 1).group()->group_id;
  s->request_merge(4, g1, 1);  // either side may propose; the lower leader id survives
  s->run_for(3.0);
  EXPECT_EQ(s.violation, "");
  groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups.begin()->first, g1);
  EXPECT_EQ(groups.begin()->second.size(), 6u);
  EXPECT_FALSE(announcements_with(s.sim, "merged").empty());
  EXPECT_EQ(s->convergence_violation(), "");
}

}  // namespace
}  // namespace swarm::groups::testing
