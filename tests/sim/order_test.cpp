// A seed gives one result whatever order the samples of a step arrive in. Over DDS the agents
// act in whatever order the scheduler gives them, and the group-formation protocol's messages
// travel on their own topic, so a member may read a peer's estimate before or after that peer's
// group messages. The in-memory bus plays such orders (EpisodeOptions::delivery_seed: a new
// random order of the agents every round, protocol messages held to the end of the round) and
// every one must give the run of the fixed order.
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "shipped.hpp"
#include "swarm/sim/simulation.hpp"

using namespace swarm;

namespace {

void expect_same_run(const sim::EpisodeResult& a, const sim::EpisodeResult& b, const std::string& what) {
  EXPECT_EQ(a.steps, b.steps) << what;
  EXPECT_EQ(a.reason, b.reason) << what;
  EXPECT_EQ(a.final_distance, b.final_distance) << what;
  ASSERT_EQ(a.trajectories.size(), b.trajectories.size()) << what;
  for (std::size_t i = 0; i < a.trajectories.size(); ++i) {
    ASSERT_EQ(a.trajectories[i].size(), b.trajectories[i].size()) << what << ", agent " << i;
    for (std::size_t k = 0; k < a.trajectories[i].size(); ++k)
      ASSERT_EQ(a.trajectories[i][k], b.trajectories[i][k]) << what << ", agent " << i << " parts at step " << k;
  }
  // The switches, each once, whatever order the agents of one step published them in.
  const auto switches = [](const sim::EpisodeResult& r) {
    std::vector<std::tuple<msg::Step, msg::AgentId, msg::Mode, msg::Mode>> v;
    for (const auto& s : r.switches) v.emplace_back(s.step, s.agent_id, s.from, s.to);
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(switches(a), switches(b)) << what;
  EXPECT_EQ(a.forced_steps, 0u) << what;
  EXPECT_EQ(b.forced_steps, 0u) << what;
}

void check_orders(scenario::Scenario s, std::initializer_list<std::uint64_t> seeds) {
  const std::string name = s.name;
  for (const std::uint64_t seed : seeds) {
    s.seed = seed;
    const sim::EpisodeResult fixed = sim::run_episode(s);
    for (std::uint64_t order = 1; order <= 4; ++order) {
      sim::EpisodeOptions o;
      o.delivery_seed = order;
      expect_same_run(fixed, sim::run_episode(s, o),
                      name + " seed " + std::to_string(seed) + ", order " + std::to_string(order));
    }
  }
}

void check_orders(const std::string& name, std::initializer_list<std::uint64_t> seeds) {
  check_orders(swarm::testing::shipped(name), seeds);
}

}  // namespace

// The run that parted over DDS at the switch back to individual exploration (step 266 of seed 1):
// a member that heard of the dissolution before it read the estimate that carried it moved on
// its own instead of to its formation target.
TEST(DeliveryOrder, TheSwitchBackToIndividualExplorationDoesNotDependOnWhenTheDissolveArrives) {
  check_orders("thesis-6.3.2-mu1.3", {1, 2, 3});
  check_orders("thesis-6.3.2-mu1.1", {1, 2});
}

TEST(DeliveryOrder, SelfOrganisedGroupsFormAndDissolveTheSameWayInAnyOrder) {
  check_orders("thesis-6.3.3-p0.90", {1, 45});
  check_orders("thesis-6.3.1-r20", {1});
}

// strategy.groups: many: requests made while other groups run, groups side by side, each
// dissolving on its own (and, in 6.3.3 seed 45, a refused request while the group runs).
TEST(DeliveryOrder, ConcurrentGroupsFormAndDissolveTheSameWayInAnyOrder) {
  check_orders("many-groups-24", {1, 2});
  scenario::Scenario s = swarm::testing::shipped("thesis-6.3.3-p0.90");
  s.strategy.switching.groups = scenario::Groups::many;
  check_orders(s, {45, 4});
}

TEST(DeliveryOrder, TrackingPairsMergeAtTheSameStepInAnyOrder) { check_orders("thesis-6.4.5-switching", {1, 2}); }

TEST(DeliveryOrder, FishSchoolsAndTheLevelSurfaceTeamDoNotDependOnOrder) {
  check_orders("thesis-5.4-pair", {1});
  check_orders("thesis-7.4-ellipsoid", {1});
}
