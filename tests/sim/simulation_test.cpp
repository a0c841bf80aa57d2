// The in-process swarm: same logic and world as the processes, lock-step semantics.
#include <gtest/gtest.h>

#include "swarm/scenario/scenario.hpp"
#include "swarm/sim/simulation.hpp"

using namespace swarm;

namespace {
scenario::Scenario shipped(const std::string& name) {
  return scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}
}  // namespace

TEST(Simulation, BowlDemoConvergesForAtLeast95PercentOfSeeds) {
  scenario::Scenario s = shipped("bowl");
  int ok = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    s.seed = seed;
    ok += sim::run_episode(s, {false}).converged ? 1 : 0;
  }
  EXPECT_GE(ok, 48);
}

TEST(Simulation, SameSeedGivesTheSameTrajectories) {
  scenario::Scenario s = shipped("bowl-latency");
  const auto a = sim::run_episode(s);
  const auto b = sim::run_episode(s);
  ASSERT_EQ(a.trajectories.size(), b.trajectories.size());
  for (std::size_t i = 0; i < a.trajectories.size(); ++i) EXPECT_EQ(a.trajectories[i], b.trajectories[i]);
  s.seed += 1;
  EXPECT_NE(sim::run_episode(s).trajectories[0], a.trajectories[0]);
}

TEST(Simulation, StepLatencyAndDropsSlowTheDescentButItStillConverges) {
  // The same agents and noise, once with prompt readings and once with every reading one step
  // late and a fifth of them lost: over 20 seeds the late, lossy swarm needs more steps.
  scenario::Scenario prompt = shipped("bowl");
  scenario::Scenario late = prompt;
  late.world.latency.steps = 1;
  late.world.latency.drop_probability = 0.2;
  late.stop.max_steps = 400;
  std::uint64_t prompt_steps = 0, late_steps = 0, dropped = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    prompt.seed = late.seed = seed;
    const auto a = sim::run_episode(prompt, {false});
    const auto b = sim::run_episode(late, {false});
    EXPECT_TRUE(a.converged) << "seed " << seed;
    EXPECT_TRUE(b.converged) << "seed " << seed;
    prompt_steps += a.steps;
    late_steps += b.steps;
    dropped += b.dropped;
  }
  EXPECT_GT(dropped, 0u);
  EXPECT_GT(late_steps, prompt_steps);
}

TEST(Simulation, RecordsOnePositionPerStepFromTheStart) {
  const auto r = sim::run_episode(shipped("bowl-latency"));
  ASSERT_EQ(r.trajectories.size(), 3u);
  for (const auto& t : r.trajectories) EXPECT_EQ(t.size(), r.steps + 1);
}

TEST(Simulation, StopsAtMaxStepsWhenTheToleranceIsUnreachable) {
  scenario::Scenario s = shipped("bowl");
  s.stop.distance_tolerance = 1e-9;
  s.stop.max_steps = 20;
  const auto r = sim::run_episode(s);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.reason, "max_steps");
  EXPECT_EQ(r.steps, 20u);
}

namespace {
int g_polls = 0;
bool stop_after_ten_polls() { return ++g_polls > 10; }
}  // namespace

TEST(Simulation, AStopRequestEndsTheEpisodeWhereItIs) {
  scenario::Scenario s = shipped("bowl");
  s.stop.distance_tolerance = 1e-9;
  s.stop.max_steps = 1000000;
  sim::EpisodeOptions o;
  o.record_trajectories = false;
  o.stop_requested = stop_after_ten_polls;
  g_polls = 0;
  const auto r = sim::run_episode(s, o);
  EXPECT_EQ(r.reason, "interrupted");
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.steps, 0u);
  EXPECT_LE(r.steps, 10u) << "polled at least once a step";
}
