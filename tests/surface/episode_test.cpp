// The shipped Sec. 7.4 scenarios on the product path: the agents' drivers on the in-memory bus
// (swarm_sim), their published surface estimates read into an episode as a recorded run's are.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "swarm/core/quantile.hpp"
#include "swarm/field/world.hpp"
#include "swarm/report/mission_record.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm/surface/episode.hpp"

namespace swarm::surface {
namespace {

scenario::Scenario shipped(const std::string& name) {
  return scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

SurfaceEpisode run_episode(scenario::Scenario s, std::uint64_t seed) {
  s.seed = seed;
  const field::World world(s.world, s.seed);
  auto e = report::surface_episode(report::mission_record(sim::run_episode(s)), world.field());
  if (!e) throw std::runtime_error("seed " + std::to_string(seed) + ": the run published no surface estimate");
  return *e;
}

double median(const std::vector<double>& v) { return core::median(v).value_or(0.0); }

constexpr int kSeeds = 5;
constexpr std::size_t kSettle = 300;  // steps (15 length units at 0.05 per step)

struct Summary {
  double level_error = 0.0;  // median over steps after settling of |z(r_c) - C|
  double max_level_error = 0.0;
  double within20 = 0.0;  // fraction of steps after settling with |direction error| <= 20 deg
  double median_abs_dir = 0.0;
};

Summary summarise(const SurfaceEpisode& e, double level) {
  std::vector<double> lv, dv;
  Summary s;
  int in = 0;
  for (std::size_t k = kSettle; k < e.steps.size(); ++k) {
    lv.push_back(std::abs(e.centre_value[k] - level));
    dv.push_back(std::abs(e.direction_error[k]));
    if (std::abs(e.direction_error[k]) <= 20.0) ++in;
    s.max_level_error = std::max(s.max_level_error, lv.back());
  }
  s.level_error = median(lv);
  s.median_abs_dir = median(dv);
  s.within20 = static_cast<double>(in) / static_cast<double>(lv.size());
  return s;
}

void check_scenario(const std::string& name) {
  const auto sc = shipped(name);
  std::vector<double> lev, maxlev, within, dir;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const auto e = run_episode(sc, static_cast<std::uint64_t>(seed));
    ASSERT_EQ(e.steps.size(), sc.stop.max_steps);
    const Summary s = summarise(e, sc.strategy.surface.level);
    lev.push_back(s.level_error);
    maxlev.push_back(s.max_level_error);
    within.push_back(s.within20);
    dir.push_back(s.median_abs_dir);
  }
  std::printf(
      "[measured] %s over %d seeds, after step %zu: median |z(r_c) - C| %.3f (max %.3f), "
      "fraction of steps with |direction error| <= 20 deg %.3f, median |direction error| %.1f deg\n",
      name.c_str(), kSeeds, kSettle, median(lev), median(maxlev), median(within), median(dir));
  // z(r_c) starts 1.7 below C = 20 (0.2 off the surface) and settles within 0.5 (2.5% of C,
  // half the 5% noise of one reading). The direction: check_direction below.
  EXPECT_LT(median(lev), 0.5);
  EXPECT_GT(median(within), 0.2) << "the direction tracking got worse than measured";
}

TEST(SurfaceScenarios, CylinderSettlesOnLevelCWithFivePercentNoise) { check_scenario("thesis-7.4-cylinder"); }

// Fig. 41 at the thesis's 5% noise: the principal-direction error of the median seed stays within
// +-20 degrees on most steps once the curvature fit has settled.
void check_direction(const std::string& name, std::size_t settle) {
  const auto sc = shipped(name);
  std::vector<double> within, dir;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const auto e = run_episode(sc, static_cast<std::uint64_t>(seed));
    ASSERT_GT(e.steps.size(), settle + 400);
    std::size_t in = 0, n = 0;
    std::vector<double> dv;
    for (std::size_t k = settle; k < e.steps.size(); ++k, ++n) {
      dv.push_back(std::abs(e.direction_error[k]));
      in += dv.back() <= 20.0;
    }
    within.push_back(static_cast<double>(in) / static_cast<double>(n));
    dir.push_back(median(dv));
  }
  std::printf(
      "[measured] %s over %d seeds after step %zu: fraction within 20 deg %.3f, median "
      "|direction error| %.1f deg\n",
      name.c_str(), kSeeds, settle, median(within), median(dir));
  EXPECT_GT(median(within), 0.9) << name;
  EXPECT_LT(median(dir), 20.0) << name;
}

// On the cylinder, whose principal frame is constant along the tracked circle, the curvature
// fit's long memory (smoothing 0.001) gets there (measured over 20 seeds after step 1000: the
// median seed keeps 99.6% of its steps within, median error 6.7 degrees).
TEST(SurfaceScenarios, CylinderTracksTheLineOfCurvatureWithinTwentyDegreesAtFivePercentNoise) {
  check_direction("thesis-7.4-cylinder", 1000);
}

// On the ellipsoid the frame turns along the path, and the formation's side is 1.5 rather than
// the thesis's 0.6 (thesis-7.4-ellipsoid says why): measured over 20 seeds after step 300, the
// median seed keeps 99% of its steps within, median error 6.6 degrees (35 degrees at side 0.6).
TEST(SurfaceScenarios, EllipsoidTracksTheLineOfCurvatureWithinTwentyDegreesAtFivePercentNoise) {
  check_direction("thesis-7.4-ellipsoid", 300);
}

// Without noise the estimates are exact up to discretisation: the centre holds C and the
// estimated principal direction is the true one, on both surfaces (the pipeline itself, with the
// noise out of the way).
TEST(SurfaceScenarios, WithoutNoiseTheCentreHoldsLevelCAndTheDirectionIsExact) {
  for (const std::string name : {"thesis-7.4-cylinder", "thesis-7.4-ellipsoid"}) {
    auto sc = shipped(name);
    sc.world.noise.percent = 0.0;
    const Summary s = summarise(run_episode(sc, 1), sc.strategy.surface.level);
    EXPECT_LT(s.max_level_error, 0.1) << name;
    EXPECT_LT(s.median_abs_dir, 5.0) << name;
    EXPECT_GT(s.within20, 0.99) << name;
  }
}

// With 1% noise the direction error stays within 20 degrees on most steps after settling.
TEST(SurfaceScenarios, WithOnePercentNoiseTheDirectionErrorStaysWithinTwentyDegrees) {
  for (const std::string name : {"thesis-7.4-cylinder", "thesis-7.4-ellipsoid"}) {
    auto sc = shipped(name);
    sc.world.noise.percent = 1.0;
    std::vector<double> lev, within;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const Summary s = summarise(run_episode(sc, static_cast<std::uint64_t>(seed)), sc.strategy.surface.level);
      lev.push_back(s.level_error);
      within.push_back(s.within20);
    }
    std::printf("[measured] %s with 1%% noise: median |z(r_c) - C| %.3f, fraction within 20 deg %.3f\n", name.c_str(),
                median(lev), median(within));
    EXPECT_LT(median(lev), 0.2) << name;
    EXPECT_GT(median(within), 0.8) << name;
  }
}
TEST(SurfaceScenarios, EllipsoidSettlesOnLevelCWithFivePercentNoise) { check_scenario("thesis-7.4-ellipsoid"); }

TEST(SurfaceEpisode, IsDeterministicForASeed) {
  const auto sc = shipped("thesis-7.4-cylinder");
  auto s = sc;
  s.stop.max_steps = 100;
  const auto a = run_episode(s, 2), b = run_episode(s, 2), c = run_episode(s, 3);
  EXPECT_EQ(a.centre_value, b.centre_value);
  EXPECT_EQ(a.direction_error, b.direction_error);
  EXPECT_NE(a.centre_value, c.centre_value);
}

TEST(SurfaceEpisode, RefusesSevenSymmetricAgentsWithTheConditionInTheMessage) {
  auto s = shipped("thesis-7.4-cylinder");
  s.agents.count = 7;
  try {
    (void)run_episode(s, 1);
    FAIL() << "7 symmetric agents accepted";
  } catch (const std::exception& e) {  // (the agents' configuration refuses it, a ScenarioError)
    EXPECT_NE(std::string(e.what()).find("(138)"), std::string::npos) << e.what();
  }
}

TEST(SurfaceEpisode, ScenarioParserRefusesTooFewAgentsForSurfaceCurve) {
  const std::string text = R"(field: {kind: cylinder3d, center: [0, 0, 0], radius: 4.5, level: 20}
agents: {count: 5, region: {min: [4.3, 0, 0], max: [4.3, 0, 0]}}
strategy: {type: surface_curve}
)";
  try {
    (void)scenario::parse_scenario(text, "five.yaml");
    FAIL() << "5 agents accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("N >= 6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("five.yaml:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarm::surface
