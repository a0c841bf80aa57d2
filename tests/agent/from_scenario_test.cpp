// The agent's configuration from a scenario file.
#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "swarm/agent/from_scenario.hpp"
#include "swarm/scenario/scenario.hpp"

using namespace swarm;

namespace {
scenario::Scenario shipped(const std::string& name) {
  return scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}
}  // namespace

TEST(ConfigFromScenario, TakesStartMotionAndGradientParametersFromTheFile) {
  const scenario::Scenario s = shipped("bowl");
  const agent::AgentConfig c = agent::config_from_scenario(s, 2);
  EXPECT_EQ(c.id, 2u);
  EXPECT_EQ(c.start, scenario::start_positions(s, s.agents.count)[2]);
  EXPECT_EQ(c.dims, 2);
  EXPECT_EQ(c.max_step, s.agents.max_step);
  EXPECT_EQ(c.gradient.step, s.strategy.gradient.step);
  EXPECT_EQ(c.seed, s.seed);
}

TEST(ConfigFromScenario, RefusesAnIdOutsideTheSwarm) {
  EXPECT_THROW(agent::config_from_scenario(shipped("bowl"), 3), scenario::ScenarioError);
}

TEST(ConfigFromScenario, MapsEveryStrategyTheAgentRuns) {
  EXPECT_EQ(agent::config_from_scenario(shipped("thesis-6.3.2-mu1.3"), 0).strategy, agent::Strategy::Switching);
  EXPECT_EQ(agent::config_from_scenario(shipped("thesis-5.4-pair"), 1).strategy, agent::Strategy::Fish);
  EXPECT_EQ(agent::config_from_scenario(shipped("thesis-5.4-eight"), 7).strategy, agent::Strategy::Fish);
  const agent::AgentConfig c = agent::config_from_scenario(shipped("thesis-6.3.1-r20"), 2);
  EXPECT_EQ(c.strategy, agent::Strategy::Switching);
  EXPECT_EQ(c.switching.razumikhin.memory, 20);
  EXPECT_EQ(c.agent_count, 3);
}

TEST(ConfigFromScenario, ATrackingScenarioGivesEveryAgentTheWholeTeam) {
  const agent::AgentConfig c = agent::config_from_scenario(shipped("thesis-6.4.5-switching"), 3);
  EXPECT_EQ(c.strategy, agent::Strategy::Tracking);
  EXPECT_EQ(c.tracking.team.agents, 4);
  EXPECT_EQ(c.tracking.team.group_size, 2);
  EXPECT_TRUE(c.tracking.team.merge);
  EXPECT_EQ(c.tracking.team.merge_params.memory, 20);
  EXPECT_DOUBLE_EQ(c.tracking.team.step, 0.1 * 0.1);  // the target's speed 0.1 times dt 0.1
  ASSERT_EQ(c.tracking.starts.size(), 4u);
  EXPECT_DOUBLE_EQ(c.tracking.starts[2].x(), 1.5);
}

TEST(ConfigFromScenario, ASurfaceScenarioStartsEveryAgentOnItsSlotOfTheFirstFormation) {
  const scenario::Scenario s = shipped("thesis-7.4-cylinder");
  const agent::AgentConfig centre = agent::config_from_scenario(s, 5);
  EXPECT_EQ(centre.strategy, agent::Strategy::Surface);
  EXPECT_EQ(centre.dims, 3);
  EXPECT_NEAR((centre.start - Vec3(4.3, 0, 0)).norm(), 0.0, 1e-12) << "agent N sits at the centre";
  const agent::AgentConfig above = agent::config_from_scenario(s, 4);
  EXPECT_NEAR((above.start - Vec3(4.3, 0, 0.3)).norm(), 0.0, 1e-12) << "agent N-1 on the normal line (z at k = 0)";
}

TEST(ConfigFromScenario, RunsEveryStrategyTypeAScenarioCanName) {
  using T = scenario::StrategyType;
  using S = agent::Strategy;
  // A shipped scenario whose agents suit the type, and the agent's strategy it must run.
  const std::map<T, std::pair<std::string, S>> runs = {
      {T::gradient, {"bowl", S::Gradient}},
      {T::switching, {"thesis-6.3.1-r5", S::Switching}},
      {T::cooperative, {"thesis-6.3.1-r5", S::Cooperative}},
      {T::fish_two, {"thesis-5.4-pair", S::Fish}},
      {T::fish_nonrigid, {"thesis-5.4-eight", S::Fish}},
      {T::fish_rigid, {"thesis-5.4-eight", S::Fish}},
      {T::track_bearing, {"thesis-6.4.5-pair", S::Tracking}},
      {T::surface_curve, {"thesis-7.4-cylinder", S::Surface}},
  };
  for (const std::string& name : scenario::strategy_types()) {
    const T type = scenario::parse_enum<T>(name).value();
    ASSERT_TRUE(runs.count(type)) << name << ": a new strategy type needs its agent strategy and a row here";
    scenario::Scenario s = shipped(runs.at(type).first);
    s.strategy.type = type;
    EXPECT_EQ(agent::config_from_scenario(s, 0).strategy, runs.at(type).second) << name;
  }
}
