// Forming groups: Alg. 4.4.4 / 6.3.1 without a central computer.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "helpers.hpp"
#include "swarm/core/quantile.hpp"

namespace swarm::groups::testing {
namespace {

// The five Khepera robots of Sec. 6.3.3, roughly as in Fig. 25 (metres).
std::vector<Vec3> five_robots() {
  return {{0.0, 0.0, 0.0}, {0.3, 0.1, 0.0}, {0.1, 0.35, 0.0}, {1.2, 1.0, 0.0}, {1.5, 0.2, 0.0}};
}

TEST(GroupFormation, Thesis633_NminThreeFormsOneGroupOfThreeAndTwoStayIndividual) {
  CheckedSim s(five_robots());
  s->run_for(1.0);  // poses known, start-up quiet period over
  s->request_help(1, 3, "not converging (p = 0.9)");
  s->run_for(2.0);
  EXPECT_EQ(s.violation, "");
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups.begin()->second, (std::vector<msg::AgentId>{1, 2, 3}));  // the two nearest
  EXPECT_EQ(free_agents(s.sim), (std::vector<msg::AgentId>{4, 5}));
  ASSERT_EQ(s->requests().size(), 1u);
  EXPECT_TRUE(s->requests()[0].committed);
  const auto formed = announcements_with(s.sim, "formed");
  ASSERT_EQ(formed.size(), 1u);
  EXPECT_EQ(formed[0].n_min, 3u);
  EXPECT_EQ(formed[0].estimator_id, 1u);
}

TEST(GroupFormation, Thesis633_NminFourFormsOneGroupOfFour) {
  CheckedSim s(five_robots());
  s->run_for(1.0);
  s->request_help(1, 4, "not converging (p = 0.91)");
  s->run_for(2.0);
  EXPECT_EQ(s.violation, "");
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups.begin()->second.size(), 4u);
  EXPECT_EQ(free_agents(s.sim).size(), 1u);
}

TEST(GroupFormation, ConcurrentRequestsNeverShareAnAgent) {
  // 12 agents on a 4 x 3 grid; agents 5, 6, 7 (neighbours of each other) ask at the same time.
  CheckedSim s(grid(12));
  s->run_for(1.0);
  s->request_help(6, 3);
  s->request_help(7, 3);
  s->request_help(5, 3);
  s->run_for(3.0);
  EXPECT_EQ(s.violation, "");
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 3u);
  std::set<msg::AgentId> seen;
  for (const auto& [id, members] : groups) {
    EXPECT_EQ(members.size(), 3u);
    for (auto a : members) EXPECT_TRUE(seen.insert(a).second) << "agent " << a << " shared";
  }
  for (auto r : {5u, 6u, 7u}) EXPECT_TRUE(seen.count(r)) << "requester " << r << " got no group";
  for (const auto& r : s->requests()) EXPECT_TRUE(r.committed) << r.reason;
}

TEST(GroupFormation, ConcurrentRequestsResolveTheSameWayForTheSameSeed) {
  auto run = [] {
    CheckedSim s(grid(12), lossy(0.2, 0.05, 0.05), {}, 42);
    s->run_for(1.0);
    s->request_help(6, 3);
    s->request_help(7, 3);
    s->request_help(5, 3);
    s->run_for(4.0);
    return groups_of(s.sim);
  };
  EXPECT_EQ(run(), run());
}

TEST(GroupFormation, OlderRequestPreemptsAReservationOfAYoungerOne) {
  // 1 and 5 both want agents 2, 3, 4 between them; 1 asks first and must get its N_min.
  CheckedSim s(line(5));
  s->run_for(1.0);
  s->request_help(1, 3);
  s->step();  // 1's request is older
  s->request_help(5, 3);
  s->run_for(3.0);
  EXPECT_EQ(s.violation, "");
  ASSERT_EQ(s->requests().size(), 2u);
  EXPECT_TRUE(s->requests()[0].committed);
  EXPECT_EQ(s->requests()[0].members.size(), 3u);
  // The younger one got what was left: 2 free agents are not enough for a group of 3 -> refused
  // with a reason, or committed with 3 if it won agents first; never a shared agent.
  EXPECT_TRUE(s->requests()[1].ended);
  EXPECT_FALSE(s->requests()[1].reason.empty());
}

TEST(GroupFormation, TooFewFreeAgentsTakesAllOfThemAndSaysSo) {
  CheckedSim s(line(4));
  form(s.sim, 1, 6, 3.0);
  EXPECT_EQ(s.violation, "");
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups.begin()->second.size(), 4u);
  ASSERT_EQ(s->requests().size(), 1u);
  EXPECT_TRUE(s->requests()[0].committed);
  EXPECT_NE(s->requests()[0].reason.find("N < N_min"), std::string::npos) << s->requests()[0].reason;
  EXPECT_EQ(announcements_with(s.sim, "formed_below_n_min").size(), 1u);
}

TEST(GroupFormation, BelowTheObservableMinimumTheRequestIsRefusedWithAReason) {
  CheckedSim s(line(2));
  form(s.sim, 1, 3, 4.0);
  ASSERT_EQ(s->requests().size(), 1u);
  EXPECT_TRUE(s->requests()[0].ended);
  EXPECT_FALSE(s->requests()[0].committed);
  EXPECT_NE(s->requests()[0].reason.find("observable minimum"), std::string::npos);
  EXPECT_TRUE(groups_of(s.sim).empty());
  EXPECT_LE(s->requests()[0].end_time_s - s->requests()[0].time_s, Config{}.request_timeout_s + 0.1);
}

TEST(GroupFormation, NminBelowTheObservableMinimumIsClampedToIt) {
  CheckedSim s(line(5));
  form(s.sim, 3, 2, 2.0);
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups.begin()->second.size(), 3u);
  EXPECT_NE(s->requests()[0].reason.find("clamped"), std::string::npos);
}

TEST(GroupFormation, AMemberOrRequesterRefusesOthersAndTheRequestMovesOn) {
  CheckedSim s(line(7));
  s->run_for(1.0);
  s->request_help(1, 3);
  s->run_for(1.0);        // group {1,2,3}
  s->request_help(4, 3);  // nearest are 3 (member) and 5: must skip 3
  s->run_for(2.0);
  EXPECT_EQ(s.violation, "");
  const auto groups = groups_of(s.sim);
  ASSERT_EQ(groups.size(), 2u);
  std::set<std::vector<msg::AgentId>> sets;
  for (auto& [g, m] : groups) sets.insert(m);
  EXPECT_TRUE(sets.count({1, 2, 3}));
  EXPECT_TRUE(sets.count({4, 5, 6}));
}

TEST(GroupFormation, FormsUnderThirtyPercentLossDuplicationAndReordering) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    CheckedSim s(grid(12), lossy(0.3, 0.1, 0.08), {}, seed);
    s->run_for(1.0);
    s->request_help(1, 3);
    s->request_help(12, 4);
    s->run_for(4.0);
    EXPECT_EQ(s.violation, "") << "seed " << seed;
    for (const auto& r : s->requests()) {
      EXPECT_TRUE(r.ended) << "seed " << seed;
      EXPECT_TRUE(r.committed) << "seed " << seed << ": " << r.reason;
    }
  }
}

TEST(GroupFormation, ARestartedAgentStaysQuietForALeaseBeforeJoining) {
  CheckedSim s(line(4));
  s->run_for(1.0);
  s->crash(2);
  s->restart(2);
  EXPECT_TRUE(s->agent(2)->quiet(s->now()));
  s->run_for(Config{}.lease_s + 0.1);
  EXPECT_FALSE(s->agent(2)->quiet(s->now()));
}

}  // namespace
}  // namespace swarm::groups::testing

namespace swarm::groups::testing {
namespace {

// Time from request to committed group and messages per formation on the simulated network
// (20 ms steps, delays <= 10 ms, no loss), for 12, 48 and 128 agents with a quarter of them
// asking at once. Printed for the record; bounded loosely.
TEST(GroupFormation, FormationTimeAndMessagesStayBoundedAt12_48_128Agents) {
  for (int n : {12, 48, 128}) {
    Rng rng(derive_seed(5, {static_cast<std::uint64_t>(n)}));
    std::vector<Vec3> pos;
    const double side = std::sqrt(static_cast<double>(n)) * 2.0;
    for (int i = 0; i < n; ++i) pos.emplace_back(rng.uniform(0, side), rng.uniform(0, side), 0.0);
    CheckedSim s(pos, NetConfig{}, {}, 5);
    s->run_for(1.0);
    const auto before = s->messages_sent() - s->messages_sent(msg::GroupMsgKind::Heartbeat);
    for (int i = 1; i <= n; i += 4) s->request_help(static_cast<msg::AgentId>(i), 3);
    s->run_for(4.0);
    EXPECT_EQ(s.violation, "");
    std::vector<double> t;
    std::size_t committed = 0;
    for (const auto& r : s->requests())
      if (r.committed) {
        ++committed;
        t.push_back(r.end_time_s - r.time_s);
      }
    ASSERT_FALSE(t.empty());
    const double p50 = *core::quantile(t, 0.5), p99 = *core::quantile(t, 0.99);
    const auto formation = s->messages_sent() - s->messages_sent(msg::GroupMsgKind::Heartbeat) - before;
    std::cout << n << " agents: " << s->requests().size() << " requests, " << committed
              << " committed, request->commit p50 " << p50 << " s, p99 " << p99 << " s, "
              << static_cast<double>(formation) / committed << " protocol messages (not heartbeats) per group formed\n";
    EXPECT_EQ(committed, s->requests().size());
    EXPECT_LT(p99, Config{}.request_timeout_s);
  }
}

// A preferred candidate (the requester's own choice) that is slow to answer: by default the
// request moves on to the next nearest free agent after candidate_timeout_s; with
// preferred_timeout_s (lock-step runs) it waits for it, so the group does not depend on timing.
std::vector<msg::AgentId> group_with_a_slow_preferred_candidate(Config cfg) {
  CheckedSim s(line(5), {}, cfg);
  s->run_for(1.0);
  s->request_help(1, 3, "help", {2, 3});
  s->pause(3);  // e.g. descheduled on a loaded machine, for less than a lease
  s->run_for(0.45);
  s->resume(3);
  s->run_for(2.0);
  EXPECT_EQ(s.violation, "");
  const auto groups = groups_of(s.sim);
  EXPECT_EQ(groups.size(), 1u);
  return groups.empty() ? std::vector<msg::AgentId>{} : groups.begin()->second;
}

TEST(GroupFormation, ASlowPreferredCandidateIsReplacedAfterTheCandidateTimeout) {
  EXPECT_EQ(group_with_a_slow_preferred_candidate(Config{}), (std::vector<msg::AgentId>{1, 2, 4}));
}

TEST(GroupFormation, WithAPreferredTimeoutASlowPreferredCandidateIsWaitedFor) {
  Config cfg;
  cfg.preferred_timeout_s = 1.5;
  EXPECT_EQ(group_with_a_slow_preferred_candidate(cfg), (std::vector<msg::AgentId>{1, 2, 3}));
}

}  // namespace
}  // namespace swarm::groups::testing
