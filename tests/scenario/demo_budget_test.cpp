// The shipped demos are tuned so that the thesis's individual gradient descent (eq. (49)-(52))
// converges well inside their step budget. This drives a minimal reference version of it through
// World::answer (lock-step, readings used at the step they are delivered), so a change to the
// scenario files or to the world model that makes the demo fail shows up here, independently of
// the agent library.
#include <gtest/gtest.h>

#include <deque>

#include "swarm/scenario/scenario.hpp"

namespace swarm::scenario {
namespace {

struct Sample {
  Vec3 r;
  double y;
};

// Gradient from the last three samples: solve eq. (50)-(51) for the 2D gradient; fall back to
// eq. (52)'s projection when the two moves are (nearly) collinear.
Vec2 gradient_estimate(const std::deque<Sample>& h) {
  const Vec2 a = (h[2].r - h[1].r).head<2>(), b = (h[1].r - h[0].r).head<2>();
  Mat2 m;
  m << a.transpose(), b.transpose();
  const Vec2 dy(h[2].y - h[1].y, h[1].y - h[0].y);
  if (std::abs(m.determinant()) > 1e-9 * a.squaredNorm()) return m.inverse() * dy;
  return dy[0] / a.squaredNorm() * a;
}

// Steps until the first agent gets within the scenario's distance tolerance (max_steps if none).
std::uint64_t steps_to_converge(const Scenario& s) {
  const field::World world(s.world, s.seed);
  const auto starts = start_positions(s, s.agents.count);
  const double delta1 = s.strategy.gradient.step;
  std::vector<Vec3> at = starts;
  std::vector<std::deque<Sample>> history(at.size());
  std::vector<std::vector<field::Answer>> pending(at.size());
  for (std::uint64_t k = 0; k < s.stop.max_steps; ++k) {
    for (std::size_t i = 0; i < at.size(); ++i) {
      if (world.distance_to_source(at[i]) < *s.stop.distance_tolerance) return k;
      msg::Pose pose;
      pose.agent_id = static_cast<msg::AgentId>(i);
      pose.step = k;
      pose.position = at[i];
      pending[i].push_back(world.answer(pose, 0.0));
      // Readings delivered by now, oldest first.
      for (auto it = pending[i].begin(); it != pending[i].end();) {
        if (it->reading.deliver_step > k) {
          ++it;
          continue;
        }
        if (!it->dropped) history[i].push_back({it->reading.position, it->reading.value});
        it = pending[i].erase(it);
      }
      while (history[i].size() > 3) history[i].pop_front();
      Rng rng(derive_seed(s.seed, {i, k, 99}));
      Vec3 move = Vec3::Zero();
      if (history[i].size() == 3) {
        const Vec2 g = gradient_estimate(history[i]);
        if (g.norm() > 0) move.head<2>() = -delta1 * g / g.norm();
      } else {
        move.head<2>() = Vec2(rng.normal(), rng.normal()).normalized() * delta1;  // explore first
      }
      move.head<2>() += Vec2(rng.normal(), rng.normal()) * s.strategy.gradient.perturbation;
      if (move.norm() > s.agents.max_step) move *= s.agents.max_step / move.norm();
      at[i] += move;
    }
  }
  return s.stop.max_steps;
}

// The shipped seed, and any other: `swarm run --seed S` must work too.
void expect_converges_for_many_seeds(const std::string& name) {
  Scenario s = load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  const std::uint64_t shipped = s.seed;
  for (const std::uint64_t seed : std::vector<std::uint64_t>{shipped, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}) {
    s.seed = seed;
    const std::uint64_t steps = steps_to_converge(s);
    EXPECT_LT(steps, s.stop.max_steps / 2) << name << " seed " << seed;
    ::testing::Test::RecordProperty(name + "_seed_" + std::to_string(seed), static_cast<int>(steps));
  }
}

TEST(ScenarioDemo, BowlConvergesWellInsideItsStepBudget) { expect_converges_for_many_seeds("bowl"); }

TEST(ScenarioDemo, BowlWithLatencyStillConvergesInsideItsStepBudget) {
  expect_converges_for_many_seeds("bowl-latency");
}

}  // namespace
}  // namespace swarm::scenario
