// 3D level-surface curve tracking (Sec. 7.4) with the agent logic in one process (swarm_sim):
// every agent steps the same surface team on the others' readings and takes its slot of the
// Fig. 38 formation; the swarm settles on the level C.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shipped.hpp"
#include "swarm/field/field.hpp"
#include "swarm/field/world.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm/surface/team.hpp"

using namespace swarm;
using swarm::testing::median;
using swarm::testing::shipped;

namespace {

TEST(SurfaceInProcess, TheAgentsKeepTheFormationAndSettleOnTheLevel) {
  constexpr int kSeeds = 5;
  constexpr std::size_t kSettle = 300;
  for (const char* name : {"thesis-7.4-cylinder", "thesis-7.4-ellipsoid"}) {
    std::vector<double> sim_level;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      scenario::Scenario s = shipped(name);
      s.seed = static_cast<std::uint64_t>(seed);
      const sim::EpisodeResult r = sim::run_episode(s);
      ASSERT_EQ(r.steps, s.stop.max_steps) << name << " seed " << seed;
      for (const auto& e : r.events) EXPECT_NE(e.kind, "surface_step_skipped") << e.detail;
      const auto field = field::make_field(s.world.field);
      // The centre agent (the last) is the formation's centre r_c.
      const auto& centre = r.trajectories.back();
      std::vector<double> lv;
      for (std::size_t k = kSettle; k < centre.size(); ++k)
        lv.push_back(std::abs(field->value(centre[k]) - s.strategy.surface.level));
      sim_level.push_back(median(lv));
      // The formation is the Fig. 38 one: the two normal agents and the centre on a line.
      const Vec3 a = r.trajectories[s.agents.count - 3].back(), b = r.trajectories[s.agents.count - 2].back();
      EXPECT_NEAR((a - centre.back()).cross(b - centre.back()).norm(), 0.0, 1e-9);
    }
    std::printf("[measured] %s, %d seeds, after step %zu: median |z(r_c) - C| %.3f\n", name, kSeeds, kSettle,
                median(sim_level));
    EXPECT_LT(median(sim_level), 1.0) << name << ": the swarm settles near the level C";
  }
}

// The agents' path is one surface::SurfaceTeam fed the world's readings of its formation: the
// published estimate of step k is that team's record of step k, to the bit.
TEST(SurfaceInProcess, ThePublishedEstimatesAreOneTeamFedTheWorldsReadings) {
  for (const char* name : {"thesis-7.4-cylinder", "thesis-7.4-ellipsoid"}) {
    scenario::Scenario s = shipped(name);
    s.seed = 3;
    s.stop.max_steps = 120;
    sim::EpisodeOptions o;
    const sim::EpisodeResult r = sim::run_episode(s, o);
    ASSERT_EQ(r.estimate_log.size(), s.stop.max_steps) << name << ": one estimate per step";

    const field::World world(s.world, s.seed);
    Vec3 rc = Vec3::Zero();
    for (const auto& a : scenario::start_positions(s, s.agents.count)) rc += a;
    surface::SurfaceTeam team(s.strategy.surface, s.agents.count, rc / s.agents.count, s.world.noise);
    VecX y(s.agents.count);
    for (const msg::GroupEstimate& e : r.estimate_log) {
      for (int i = 0; i < s.agents.count; ++i) {
        msg::Pose p;
        p.agent_id = static_cast<msg::AgentId>(i);
        p.step = e.step;
        p.position = team.formation()[static_cast<std::size_t>(i)];
        y[i] = world.answer(p, 0.0).reading.value;
      }
      team.step(y);
      const surface::SurfaceRecord& t = team.last();
      ASSERT_EQ(e.step, t.k) << name;
      ASSERT_EQ(e.center, t.centre) << name << " step " << e.step;
      ASSERT_EQ(Vec3(e.state[4], e.state[5], e.state[6]), t.x1) << name << " step " << e.step;
      ASSERT_EQ(e.value, t.estimated_value) << name << " step " << e.step;
    }
  }
}

}  // namespace
