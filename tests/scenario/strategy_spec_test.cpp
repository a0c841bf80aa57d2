// The strategy types of Ch. V-VI in scenario files: defaults, the shipped thesis runs' parameters.
#include <gtest/gtest.h>

#include <string>

#include "swarm/scenario/scenario.hpp"

namespace swarm::scenario {
namespace {

Scenario shipped(const std::string& name) {
  return load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

TEST(ScenarioStrategy, ListsEveryStrategyType) {
  EXPECT_EQ(strategy_types(),
            (std::vector<std::string>{"gradient", "switching", "cooperative", "fish_two", "fish_nonrigid", "fish_rigid",
                                      "track_bearing", "surface_curve"}));
}

TEST(ScenarioStrategy, SwitchingDefaultsAreTheSimplifiedRazumikhinWithKalman) {
  const Scenario s = parse_scenario(
      "field: {kind: bowl}\nagents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
      "strategy: {type: switching}\n",
      "s.yaml");
  EXPECT_EQ(s.strategy.type, StrategyType::switching);
  EXPECT_EQ(s.strategy.switching.memory, 20);
  EXPECT_TRUE(s.strategy.switching.simplified);
  EXPECT_TRUE(s.strategy.switching.switch_back);
  EXPECT_EQ(s.strategy.switching.filter, Filter::kalman);
  EXPECT_EQ(s.strategy.switching.nmin.variant, scenario::NminVariant::all);
  EXPECT_DOUBLE_EQ(s.strategy.switching.step, s.strategy.gradient.step);
}

TEST(ScenarioStrategy, RhoOrEpsilonSelectTheGeneralRazumikhinCondition) {
  const Scenario s = parse_scenario(
      "field: {kind: bowl}\nagents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
      "strategy: {type: switching, rho: 0.01, epsilon: 0.05, memory: 7}\n",
      "s.yaml");
  EXPECT_FALSE(s.strategy.switching.simplified);
  EXPECT_DOUBLE_EQ(s.strategy.switching.epsilon, 0.05);
  EXPECT_EQ(s.strategy.switching.r_c, 7);
}

TEST(ScenarioStrategy, CooperativeNeverSwitchesBackByDefault) {
  const Scenario s = parse_scenario(
      "field: {kind: bowl}\nagents: {positions: [[0, 0], [1, 0], [0, 1]]}\n"
      "strategy: {type: cooperative, filter: hinf, gamma: 5}\n",
      "s.yaml");
  EXPECT_FALSE(s.strategy.switching.switch_back);
  EXPECT_EQ(s.strategy.switching.filter, Filter::hinf);
  EXPECT_DOUBLE_EQ(s.strategy.switching.gamma, 5);
}

TEST(ScenarioStrategy, RigidFishDropsTheConstantC) {
  const Scenario s = parse_scenario(
      "field: {kind: bowl}\nagents: {positions: [[0, 0], [1, 0], [2, 0]]}\n"
      "strategy: {type: fish_rigid, kd: 2}\n",
      "s.yaml");
  EXPECT_DOUBLE_EQ(s.strategy.fish.c, 0.0);
  EXPECT_DOUBLE_EQ(s.strategy.fish.kd, 2.0);
}

TEST(ScenarioStrategy, ShippedThesisRunsCarryTheThesisParameters) {
  const Scenario r5 = shipped("thesis-6.3.1-r5");
  EXPECT_EQ(r5.strategy.type, StrategyType::switching);
  EXPECT_EQ(r5.strategy.switching.memory, 5);
  EXPECT_EQ(r5.strategy.switching.filter, Filter::hinf);
  EXPECT_DOUBLE_EQ(r5.strategy.switching.gamma, 3);
  EXPECT_DOUBLE_EQ(r5.strategy.switching.radius, 0.2);
  EXPECT_DOUBLE_EQ(r5.strategy.switching.w, 0.01);
  EXPECT_EQ(r5.agents.count, 3);
  EXPECT_EQ(shipped("thesis-6.3.1-r60").strategy.switching.memory, 60);

  const Scenario mu = shipped("thesis-6.3.2-mu1.3");
  EXPECT_DOUBLE_EQ(mu.strategy.switching.mu, 1.3);
  ASSERT_EQ(mu.world.noise.schedule.size(), 2u);
  EXPECT_EQ(mu.world.noise.schedule[0].from_step, 80u);
  EXPECT_DOUBLE_EQ(mu.world.noise.schedule[0].level, 30);
  EXPECT_EQ(mu.world.noise.schedule[1].from_step, 250u);
  EXPECT_DOUBLE_EQ(shipped("thesis-6.3.2-mu1.1").strategy.switching.mu, 1.1);

  const Scenario p90 = shipped("thesis-6.3.3-p0.90");
  EXPECT_EQ(p90.agents.count, 5);
  EXPECT_EQ(p90.strategy.switching.nmin.variant, scenario::NminVariant::thesis);
  EXPECT_DOUBLE_EQ(p90.strategy.switching.nmin.p, 0.9);
  EXPECT_DOUBLE_EQ(p90.strategy.switching.nmin.epsilon, 50);
  EXPECT_DOUBLE_EQ(p90.strategy.switching.nmin.m, 1.5);
  EXPECT_DOUBLE_EQ(shipped("thesis-6.3.3-p0.91").strategy.switching.nmin.p, 0.91);

  EXPECT_EQ(shipped("thesis-5.4-pair").strategy.type, StrategyType::fish_two);
  const Scenario eight = shipped("thesis-5.4-eight");
  EXPECT_EQ(eight.strategy.type, StrategyType::fish_nonrigid);
  EXPECT_EQ(eight.agents.count, 8);
}

}  // namespace
TEST(ScenarioStrategy, TrackingTakesOneTargetOrAListAndAssignsGroupsToTargetsInTurn) {
  const Scenario one = parse_scenario(
      "field: {kind: bowl}\nagents: {positions: [[0, 0], [1, 0]]}\n"
      "strategy: {type: track_bearing, target: {position: [3, 4], velocity: [0.1, 0]}}\n",
      "s.yaml");
  ASSERT_EQ(one.world.targets.size(), 1u);
  EXPECT_EQ(one.world.targets[0].position, Vec2(3, 4));
  const Scenario two = parse_scenario(
      "field: {kind: bowl}\nagents: {positions: [[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [5, 0]]}\n"
      "strategy:\n  type: track_bearing\n  targets:\n    - {position: [3, 4]}\n    - {position: [-2, -5], velocity: [0, 0.2], turn_rate: 0.1}\n",
      "s.yaml");
  ASSERT_EQ(two.world.targets.size(), 2u);
  EXPECT_EQ(two.world.targets[1].velocity, Vec2(0, 0.2));
  EXPECT_DOUBLE_EQ(two.world.targets[1].turn_rate, 0.1);
  // Group g (agents 2g, 2g + 1) tracks target g mod 2.
  std::vector<int> of;
  for (int a = 0; a < 6; ++a) of.push_back(two.strategy.track.target_of_agent(a));
  EXPECT_EQ(of, (std::vector<int>{0, 0, 1, 1, 0, 0}));
}

}  // namespace swarm::scenario
