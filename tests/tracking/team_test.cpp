// The tracking team (Alg. 6.4.1): the per-group EKF, slots and merge that every agent process and
// the in-process episode run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "swarm/tracking/team.hpp"

namespace swarm::tracking {
namespace {

TeamParams pairs(int agents, bool merge = false) {
  TeamParams p;
  p.agents = agents;
  p.group_size = 2;
  p.merge = merge;
  p.merge_params.memory = 2;
  return p;
}

std::vector<TeamBearing> exact(const Vec2& target, const std::vector<Vec2>& at) {
  std::vector<TeamBearing> b;
  for (std::size_t i = 0; i < at.size(); ++i) b.push_back({static_cast<int>(i), at[i], bearing(target, at[i])});
  return b;
}

TEST(TrackTeam, RefusesATeamThatIsNotWholeGroupsOrLacksStarts) {
  EXPECT_THROW(TrackTeam(pairs(3), {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}), std::invalid_argument);
  EXPECT_THROW(TrackTeam(pairs(4), {Vec2(0, 0), Vec2(1, 0)}), std::invalid_argument);
  TeamParams bad = pairs(2);
  bad.sigma_w = 0.0;
  EXPECT_THROW(TrackTeam(bad, {Vec2(0, 0), Vec2(1, 0)}), std::invalid_argument);
}

TEST(TrackTeam, AGroupStartsFromTheFixOfItsFirstBearingsAndGoesToTheOptimalSlots) {
  const std::vector<Vec2> at{Vec2(-1, 0), Vec2(1, 0)};
  TrackTeam team(pairs(2), at);
  EXPECT_FALSE(team.slot_of(0).has_value()) << "no slot before the first step";
  EXPECT_FALSE(team.step(exact(Vec2(0, 5), at)));
  const TeamGroup& g = team.group_of(1);
  ASSERT_TRUE(g.initialised);
  EXPECT_NEAR((g.ekf.state().head<2>() - Vec2(0, 5)).norm(), 0.0, 1e-9);  // the triangulated fix
  EXPECT_EQ(g.ekf.state().tail<2>(), Vec2::Zero());
  // The centre moved v towards the estimate (eq. (119)); the slots solve eq. (116) about the
  // estimate and are centred on the centre.
  EXPECT_NEAR(g.centre.y(), team.params().step, 1e-12);
  const auto s0 = team.slot_of(0), s1 = team.slot_of(1);
  ASSERT_TRUE(s0 && s1);
  EXPECT_NEAR(((*s0 + *s1) / 2 - g.centre).norm(), 0.0, 1e-9);
  std::vector<double> theta, d;
  for (const Vec2& s : {*s0, *s1}) {
    theta.push_back(bearing(g.ekf.state().head<2>(), s));
    d.push_back((g.ekf.state().head<2>() - s).norm());
  }
  EXPECT_NEAR(optimality_residual(theta, d).norm(), 0.0, 1e-9);
}

TEST(TrackTeam, AMemberWithoutABearingDropsOutAndAGroupWithoutAnyOnlyPredicts) {
  const std::vector<Vec2> at{Vec2(-1, 0), Vec2(1, 0)};
  TeamParams p = pairs(2);
  TrackTeam team(p, at);
  team.step(exact(Vec2(0, 5), at));
  const Vec4 s1 = team.group_of(0).ekf.state();
  const Mat4 p1 = team.group_of(0).ekf.covariance();
  team.step({});  // nobody's bearing arrived: the prediction of eq. (108) stands
  EXPECT_NEAR((team.group_of(0).ekf.state() - transition(p.dt) * s1).norm(), 0.0, 1e-12);
  const Mat4 predicted = transition(p.dt) * p1 * transition(p.dt).transpose() + process_noise(p.dt, p.sigma_v);
  EXPECT_NEAR((team.group_of(0).ekf.covariance() - predicted).norm(), 0.0, 1e-12);
  // One member's bearing still updates the filter: the covariance ends below the prediction.
  auto one = exact(Vec2(0, 5), at);
  one.pop_back();
  const Mat4 p2 = team.group_of(0).ekf.covariance();
  const double prediction =
      (transition(p.dt) * p2 * transition(p.dt).transpose() + process_noise(p.dt, p.sigma_v)).trace();
  team.step(one);
  EXPECT_LT(team.group_of(0).ekf.covariance().trace(), prediction - 1e-6);
}

TEST(TrackTeam, TheOrderInWhichBearingsArriveDoesNotChangeTheTeam) {
  // What lets every agent of a distributed run keep the same team: bearings are taken in member
  // order, whatever order they came in.
  const std::vector<Vec2> at{Vec2(-1, 0), Vec2(1, 0), Vec2(2, 0), Vec2(3, 0)};
  TrackTeam a(pairs(4, true), at), b(pairs(4, true), at);
  for (int k = 0; k < 30; ++k) {
    auto bs = exact(Vec2(0.1 * k, 5), at);
    for (auto& x : bs) x.theta += 0.01 * std::sin(3.0 * k + x.agent);
    a.step(bs);
    std::reverse(bs.begin(), bs.end());
    b.step(bs);
  }
  ASSERT_EQ(a.groups().size(), b.groups().size());
  for (std::size_t g = 0; g < a.groups().size(); ++g) {
    EXPECT_EQ(a.groups()[g].ekf.state(), b.groups()[g].ekf.state());  // bit for bit
    EXPECT_EQ(a.groups()[g].centre, b.groups()[g].centre);
  }
}

TEST(TrackTeam, PairsMergeIntoOneGroupWhenTheCostStopsFalling) {
  // Centres that cannot move (v = 0) and a target that recedes: the cost of eq. (117) grows every
  // step, so once the memory (r = 2) is full the condition of Alg. 6.4.1 fails and the pairs merge.
  const std::vector<Vec2> at{Vec2(-1, 0), Vec2(1, 0), Vec2(3, 0), Vec2(5, 0)};
  TeamParams p = pairs(4, true);
  p.step = 0.0;
  TrackTeam team(p, at);
  std::vector<int> merged_at;
  for (int k = 0; k < 12; ++k)
    if (team.step(exact(Vec2(2, 4 + 0.5 * k), at))) {
      merged_at.push_back(k);
      for (const int t : team.due()) team.merge(t);
    }
  ASSERT_EQ(merged_at.size(), 1u) << "one merge, then a single group";
  EXPECT_EQ(merged_at[0], 3);  // memory full at k = 2 (armed), the rise at k = 3 completes it
  ASSERT_EQ(team.groups().size(), 1u);
  const TeamGroup& g = team.groups().front();
  EXPECT_EQ(g.members, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(g.id, 3u);                                      // the next free id after groups 1 and 2
  EXPECT_NEAR((g.centre - Vec2(2, 0)).norm(), 0.0, 1e-12);  // the mean of the pairs' centres
  EXPECT_EQ(&team.group_of(0), &team.group_of(3));
  EXPECT_THROW(team.merge(0), std::logic_error);
}

TEST(TrackTeam, AFailedConditionIsReportedButTheGroupsMergeOnlyWhenTheCallerSaysSo) {
  // An agent process merges once the group-formation service has committed the merged group:
  // until then the pairs go on as they were, each with its own filter and formation.
  const std::vector<Vec2> at{Vec2(-1, 0), Vec2(1, 0), Vec2(3, 0), Vec2(5, 0)};
  TeamParams p = pairs(4, true);
  p.step = 0.0;
  TrackTeam team(p, at);
  int failed = 0;
  for (int k = 0; k < 6; ++k) failed += team.step(exact(Vec2(2, 4 + 0.5 * k), at)) ? 1 : 0;
  EXPECT_GE(failed, 1);
  ASSERT_EQ(team.groups().size(), 2u) << "nothing merged by itself";
  const Vec2 mean = 0.5 * (team.groups()[0].centre + team.groups()[1].centre);
  EXPECT_EQ(team.due(), std::vector<int>{0});
  const TeamGroup& g = team.merge(0);
  EXPECT_EQ(g.members, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_NEAR((g.centre - mean).norm(), 0.0, 1e-12);
}

TEST(TrackTeam, WithTwoTargetsEachGroupTracksItsOwnAndOnlyThatTargetsGroupsMerge) {
  // Four pairs, two targets: pairs 0 and 2 track target 0, pairs 1 and 3 target 1, each on its
  // members' bearings of its own target. Target 1 recedes from its still pairs (v = 0), so only
  // its condition of Alg. 6.4.1 fails, and merging it leaves target 0's pairs as they were.
  std::vector<Vec2> at;
  for (int i = 0; i < 8; ++i) at.emplace_back(-3.5 + i, 0.0);
  TeamParams p = pairs(8, true);
  p.targets = 2;
  p.step = 0.0;
  TrackTeam team(p, at);
  ASSERT_EQ(team.groups().size(), 4u);
  EXPECT_EQ(team.group_of(0).target, 0);
  EXPECT_EQ(team.group_of(2).target, 1);
  EXPECT_EQ(team.group_of(4).target, 0);
  const auto both = [&](int k) {
    std::vector<TeamBearing> b;
    for (std::size_t i = 0; i < at.size(); ++i) {
      b.push_back({static_cast<int>(i), at[i], bearing(Vec2(0, 4), at[i]), 0});             // target 0 stays
      b.push_back({static_cast<int>(i), at[i], bearing(Vec2(1, -4 - 0.5 * k), at[i]), 1});  // target 1 recedes
    }
    return b;
  };
  std::vector<int> due;
  for (int k = 0; k < 12 && due.empty(); ++k)
    if (team.step(both(k))) due = team.due();
  ASSERT_EQ(due, std::vector<int>{1}) << "only the receding target's pairs";
  // Each pair's estimate is its own target (exact bearings).
  EXPECT_LT((team.group_of(0).ekf.state().head<2>() - Vec2(0, 4)).norm(), 0.2);
  EXPECT_LT(team.group_of(2).ekf.state().head<2>().y(), -4.0);
  const TeamGroup& g = team.merge(1);
  EXPECT_EQ(g.members, (std::vector<int>{2, 3, 6, 7}));
  EXPECT_EQ(g.target, 1);
  ASSERT_EQ(team.groups().size(), 3u);
  EXPECT_EQ(team.group_of(0).members, (std::vector<int>{0, 1}));
  EXPECT_EQ(team.group_of(4).members, (std::vector<int>{4, 5}));
  EXPECT_THROW(team.merge(1), std::logic_error) << "target 1 has one group now";
  EXPECT_THROW(TrackTeam(
                   [&] {
                     TeamParams q = pairs(2);
                     q.targets = 2;
                     return q;
                   }(),
                   {Vec2(0, 0), Vec2(1, 0)}),
               std::invalid_argument)
      << "two targets for one group";
}

}  // namespace
}  // namespace swarm::tracking
