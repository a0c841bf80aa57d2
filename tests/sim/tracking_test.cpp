// Bearings-only tracking (Sec. 6.4.5) with the agent logic in one process (swarm_sim): the agents
// step the tracking team on each other's bearings, and the group-formation service commits their
// pairs and the merge. Figures are printed for the notes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "shipped.hpp"
#include "swarm/field/target.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm/thesis/reference.hpp"

using namespace swarm;
using swarm::testing::median;
using swarm::testing::shipped;

namespace {

// The distance from the agents' centroid to the true target at the last step.
double final_distance(const scenario::Scenario& s, const sim::EpisodeResult& r) {
  Vec2 c = Vec2::Zero();
  for (const auto& t : r.trajectories) c += t.back().head<2>();
  c /= static_cast<double>(r.trajectories.size());
  const auto target = field::target_state(s.world.targets[0], static_cast<double>(r.steps) * s.clock.dt);
  return (c - target.head<2>()).norm();
}

TEST(TrackingInProcess, TheServiceCommitsThePairsAndTheirMergeAndEveryAgentMergesAtThatStep) {
  constexpr int kSeeds = 9;
  std::vector<double> sim_merge, sim_distance;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    scenario::Scenario s = shipped("thesis-6.4.5-switching");
    s.seed = static_cast<std::uint64_t>(seed);
    const sim::EpisodeResult r = sim::run_episode(s);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.steps, s.stop.max_steps) << "a tracking run runs its course";
    std::multiset<std::uint64_t> merges;
    for (const auto& e : r.events)
      if (e.kind == "groups_merged") merges.insert(nlohmann::json::parse(e.detail)["step"].get<std::uint64_t>());
    ASSERT_EQ(merges.size(), 4u) << "seed " << seed << ": every one of the 4 agents merges once";
    EXPECT_EQ(merges.count(*merges.begin()), 4u) << "seed " << seed << ": at the same step";
    // The groups are the group-formation service's: it committed both pairs at the first step,
    // and the merge (Alg. 6.4.1 S7) at the step the agents merged their teams.
    std::string log;
    bool pairs = false, merged = false;
    std::set<std::vector<msg::AgentId>> at_first;
    for (const auto& g : r.groups) {
      log += std::to_string(g.step) + " " + g.kind + " {" + std::to_string(g.members.size()) + "}; ";
      if (g.step == 1 && g.kind == "committed") at_first.insert(g.members);
      if (g.step == *merges.begin() + 1 && g.members == std::vector<msg::AgentId>{0, 1, 2, 3}) merged = true;
    }
    pairs = at_first == std::set<std::vector<msg::AgentId>>{{0, 1}, {2, 3}};
    EXPECT_TRUE(pairs) << "seed " << seed << ": " << log;
    EXPECT_TRUE(merged) << "seed " << seed << ": merged at " << *merges.begin() << ": " << log;
    sim_merge.push_back(static_cast<double>(*merges.begin()));
    sim_distance.push_back(final_distance(s, r));
  }
  std::printf("[measured] switching, %d seeds: merge step median %.0f, final agents-target distance median %.3f\n",
              kSeeds, median(sim_merge), median(sim_distance));
  // Sec. 6.4.5: the pairs merge early in the run (the thesis's one run: near step 65; here the
  // merge condition fails sooner, MISSION.md), and the group then holds its distance: the
  // tolerances of `swarm reproduce` (thesis/reference.hpp).
  EXPECT_LE(median(sim_merge), thesis::check("6.4.5-switching", thesis::Metric::FirstMergeStep).hi);
  EXPECT_LE(median(sim_distance), thesis::check("6.4.5-switching", thesis::Metric::FinalDistance).hi);
}

TEST(TrackingInProcess, APairWithoutMergeNeverMerges) {
  scenario::Scenario s = shipped("thesis-6.4.5-pair");
  s.stop.max_steps = 100;
  const sim::EpisodeResult r = sim::run_episode(s);
  for (const auto& e : r.events) EXPECT_NE(e.kind, "groups_merged");
  EXPECT_GT(r.estimates, 90u) << "one estimate per step from the pair's lower member";
}

TEST(TrackingInProcess, WithTwoTargetsEachTargetsPairsMergeOnTheirOwnAndEveryGroupEndsNearItsTarget) {
  // tracking-two-targets: the service commits four pairs, then merges the pairs of each target
  // into a group of four at that target's own step; the two groups of four end near their targets.
  const scenario::Scenario s = shipped("tracking-two-targets");
  const sim::EpisodeResult r = sim::run_episode(s);
  std::map<int, std::set<std::uint64_t>> merged_at;  // target -> steps
  std::map<int, std::vector<int>> members;
  for (const auto& e : r.events)
    if (e.kind == "groups_merged") {
      const auto d = nlohmann::json::parse(e.detail);
      merged_at[d["target"].get<int>()].insert(d["step"].get<std::uint64_t>());
      members[d["target"].get<int>()] = d["members"].get<std::vector<int>>();
    }
  ASSERT_EQ(merged_at.size(), 2u);
  EXPECT_EQ(merged_at[0].size(), 1u) << "every agent merges target 0's pairs at the same step";
  EXPECT_EQ(merged_at[1].size(), 1u);
  EXPECT_EQ(members[0], (std::vector<int>{0, 1, 4, 5}));
  EXPECT_EQ(members[1], (std::vector<int>{2, 3, 6, 7}));
  std::set<std::vector<msg::AgentId>> committed;
  for (const auto& g : r.groups)
    if (g.kind == "committed") committed.insert(g.members);
  EXPECT_EQ(committed, (std::set<std::vector<msg::AgentId>>{{0, 1}, {2, 3}, {4, 5}, {6, 7}}));
  for (int t = 0; t < 2; ++t) {
    Vec2 c = Vec2::Zero();
    for (const int a : members[t]) c += r.trajectories[static_cast<std::size_t>(a)].back().head<2>();
    const auto truth =
        field::target_state(s.world.targets[static_cast<std::size_t>(t)], static_cast<double>(r.steps) * s.clock.dt);
    const double d = (c / 4.0 - truth.head<2>()).norm();
    std::printf("[measured] two targets: target %d merged at step %llu, final agents-target distance %.3f\n", t,
                static_cast<unsigned long long>(*merged_at[t].begin()), d);
    EXPECT_LT(d, 4.5) << "target " << t;
    EXPECT_GT(d, 3.0) << "the group keeps its distance (eq. (119) stops short of the target)";
  }
}

}  // namespace
