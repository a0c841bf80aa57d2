// Membership under faults: crashes, pauses, restarts, liveliness reports; dissolve and merge.
#include <gtest/gtest.h>

#include "helpers.hpp"

namespace swarm::groups::testing {
namespace {

const GroupMember& at(SimNet& s, msg::AgentId a) { return *s.agent(a); }

TEST(GroupMembership, ACrashedMemberIsReplacedAndTheGroupAnnouncesIt) {
  CheckedSim s(grid(12));
  form(s.sim, 6, 3);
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
  form(s.sim, 1, 4);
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
  form(s.sim, 1, 3);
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
  form(s.sim, 2, 3);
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
  form(s.sim, 1, 3);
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
  form(s.sim, 1, 3);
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
  form(s.sim, 1, 3);
  const auto before = groups_of(s.sim);
  s->pause(2);
  s->run_for(0.2);
  s->resume(2);
  s->run_for(1.0);
  EXPECT_EQ(groups_of(s.sim), before);
}

TEST(GroupMembership, ARestartedMemberComesBackAsAFreeAgent) {
  CheckedSim s(line(6));
  form(s.sim, 1, 3);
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

TEST(GroupMembership, TwelveAgentsThreeConcurrentRequestsThenAMemberIsKilledAndItsGroupReforms) {
  CheckedSim s(grid(12));
  s->run_for(1.0);
  s->request_help(5, 3);
  s->request_help(6, 3);
  s->request_help(7, 3);
  s->run_for(2.0);
  auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 3u);
  // kill a non-requester member of the first group (SIGKILL: no Leave, no liveliness report)
  const auto& [gid, members] = *groups.begin();
  msg::AgentId victim = 0;
  for (auto a : members)
    if (a != 5 && a != 6 && a != 7) victim = a;
  ASSERT_NE(victim, 0u);
  const auto announced = s->announcements().size();
  s->crash(victim);
  s->run_for(3.0);
  EXPECT_EQ(s.violation, "");
  groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 3u);
  ASSERT_TRUE(groups.count(gid));
  EXPECT_EQ(groups.at(gid).size(), 3u);
  EXPECT_FALSE(std::count(groups.at(gid).begin(), groups.at(gid).end(), victim));
  bool lost = false, recruited = false;
  for (std::size_t i = announced; i < s->announcements().size(); ++i) {
    const auto& a = s->announcements()[i];
    if (a.group_id != gid) continue;
    lost |= a.change == "recruiting" || a.change == "member_lost";
    recruited |= a.change == "recruited";
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(recruited);
  EXPECT_EQ(s->convergence_violation(), "");
}

TEST(GroupMembership, AReservedAgentWhoseRequesterCrashesIsFreeAgainWithinALease) {
  CheckedSim s(line(4));
  s->run_for(1.0);
  s->request_help(1, 4);
  s->step();  // requests delivered, acceptances on their way
  ASSERT_EQ(s->agent(2)->role(), Role::Reserved);
  s->crash(1);
  const Config cfg;
  s->run_for(cfg.reserve_timeout_s + cfg.lease_s + cfg.clock_margin_s + 0.1);
  for (msg::AgentId a : {2u, 3u, 4u}) {
    EXPECT_EQ(s->agent(a)->role(), Role::Free) << a;
    EXPECT_FALSE(s->agent(a)->quiet(s->now())) << a;
  }
  EXPECT_EQ(s.violation, "");
}

TEST(GroupMember, IgnoresDuplicatesAndSeesARestartInTheSequenceNumber) {
  Config cfg;
  GroupMember m(1, cfg);
  m.tick(0.0);
  m.tick(1.0);  // quiet period over
  msg::Pose p;
  p.agent_id = 2;
  p.position = Vec3(1, 0, 0);
  m.on_pose(p, 1.0);
  msg::GroupMessage r;
  r.sender = 2;
  r.seq = 5;
  r.kind = msg::GroupMsgKind::Request;
  r.request_id = r.group_id = (2ull << 32) | 1;
  r.recipients = {1};
  r.n_min = 3;
  r.time_s = 1.0;
  m.on_message(r, 1.0);
  EXPECT_EQ(m.role(), Role::Reserved);
  EXPECT_EQ(m.take_outbox().size(), 1u);  // Accept
  m.on_message(r, 1.01);                  // duplicate: dropped
  EXPECT_TRUE(m.take_outbox().empty());
  msg::GroupMessage a = r;  // Abort from the same incarnation releases us at once
  a.seq = 6;
  a.kind = msg::GroupMsgKind::Abort;
  m.on_message(a, 1.02);
  EXPECT_EQ(m.role(), Role::Free);
  EXPECT_FALSE(m.quiet(1.02));
  m.on_message(
      [&] {
        auto x = r;
        x.seq = 7;
        x.time_s = 1.03;
        return x;
      }(),
      1.03);
  EXPECT_EQ(m.role(), Role::Reserved);
  // The requester restarts (incarnation 1 in the high bits): our reservation with its past life
  // ends, and we wait out our grant to it before promising anything again.
  msg::GroupMessage hb;
  hb.sender = 2;
  hb.seq = (1ull << 32) | 1;
  hb.kind = msg::GroupMsgKind::Refuse;
  hb.recipients = {1};
  m.on_message(hb, 1.05);
  EXPECT_EQ(m.role(), Role::Free);
  EXPECT_TRUE(m.quiet(1.05));
}

TEST(GroupMember, TheSameInputsGiveTheSameOutputs) {
  auto run = [] {
    CheckedSim s(grid(12), NetConfig{0.25, 0.05, 0.0005, 0.05}, {}, 99);
    s->trace_enabled = true;
    s->run_for(1.0);
    s->request_help(2, 4);
    s->request_help(11, 3);
    s->run_for(0.5);
    s->crash(3);
    s->run_for(3.0);
    return s->trace;
  };
  EXPECT_EQ(run(), run());
}

TEST(GroupLifecycle, DissolveOnSwitchBackFreesEveryMember) {
  CheckedSim s(line(6));
  form(s.sim, 1, 4);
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
