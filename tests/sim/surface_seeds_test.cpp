// 3D level-surface curve tracking (Sec. 7.4) on the product path over 20 seeds: the agent logic
// (every agent stepping the same surface team on the others' readings) run by sim::run_episode,
// which gives the trajectories of `swarm run` in lock-step. The figures are the ones `swarm
// report` gives for a surface run (report/src/surface_run.cpp): per published estimate (one per
// step, filter "surface"), the principal-direction error of its x1 at its centre against the
// true frame of the level surface there, over the run's second half.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "shipped.hpp"
#include "swarm/field/field.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm/surface/surface.hpp"
#include "swarm/thesis/reference.hpp"

using namespace swarm;
using swarm::testing::median;
using swarm::testing::shipped;

namespace {

struct RunFigures {
  double direction_median = 0.0;  // median |direction error| over the second half, degrees
  double within20 = 0.0;          // fraction of the second half's steps with |error| <= 20 degrees
  double level_median = 0.0;      // median |z(r_c) - C| over the second half
  double max_abs_height = 0.0;    // largest |r_c . e_z| (the cylinder's circle is at height 0)
  double final_height = 0.0;      // r_c . e_z at the last step
};

// centres[k], errors[k]: the centre and the signed principal-direction error (degrees) of step k.
RunFigures figures(const std::vector<Vec3>& centres, const std::vector<double>& errors, const field::Field& f,
                   double level) {
  RunFigures r;
  const std::size_t n = centres.size(), from = n / 2;
  std::vector<double> dv, lv;
  std::size_t within = 0;
  for (std::size_t k = from; k < n; ++k) {
    const double d = std::abs(errors[k]);
    dv.push_back(d);
    within += d <= 20.0;
    lv.push_back(std::abs(f.value(centres[k]) - level));
    r.max_abs_height = std::max(r.max_abs_height, std::abs(centres[k].z()));
  }
  r.direction_median = median(dv);
  r.within20 = dv.empty() ? 0.0 : static_cast<double>(within) / static_cast<double>(dv.size());
  r.level_median = median(lv);
  r.final_height = n ? centres.back().z() : 0.0;
  return r;
}

// The product path: sim::run_episode's published surface estimates (one per step).
RunFigures product_path(const scenario::Scenario& s, const field::Field& f) {
  sim::EpisodeOptions o;
  o.record_trajectories = false;
  const sim::EpisodeResult r = sim::run_episode(s, o);
  std::vector<Vec3> centres;
  std::vector<double> errors;
  msg::Step last = 0;
  for (const auto& e : r.estimate_log) {
    if (e.filter != "surface" || e.state.size() != 10) continue;
    if (!centres.empty() && e.step == last) continue;  // one estimate per step
    last = e.step;
    centres.push_back(e.center);
    errors.push_back(
        surface::direction_error_deg(surface::true_principal(f, e.center), Vec3(e.state[4], e.state[5], e.state[6])));
  }
  EXPECT_EQ(centres.size(), s.stop.max_steps) << s.name << " seed " << s.seed << ": a step without an estimate";
  return figures(centres, errors, f, s.strategy.surface.level);
}

struct Distribution {
  std::vector<double> direction, within, level, height;
  void add(const RunFigures& r) {
    direction.push_back(r.direction_median);
    within.push_back(r.within20);
    level.push_back(r.level_median);
    height.push_back(r.max_abs_height);
  }
  static double q(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<std::size_t>(std::lround(p * static_cast<double>(v.size() - 1)))];
  }
  void print(const char* what, const std::string& name) const {
    std::printf(
        "[measured] %s %s over %zu seeds (second half): median |direction error| %.1f deg (worst %.1f), "
        "within +-20 deg %.1f%% (worst %.1f%%, %zu of %zu runs >= 90%%), median |z(r_c) - C| %.3f, "
        "max |height of r_c| median %.2f (worst %.2f)\n",
        name.c_str(), what, direction.size(), median(direction), q(direction, 1.0), 100 * median(within),
        100 * q(within, 0.0),
        static_cast<std::size_t>(std::count_if(within.begin(), within.end(), [](double w) { return w >= 0.9; })),
        within.size(), median(level), median(height), q(height, 1.0));
  }
};

int seeds() {
  const char* e = std::getenv("SWARM_SURFACE_SEEDS");
  return e ? std::max(1, std::atoi(e)) : 20;
}

Distribution measure(const std::string& name) {
  const scenario::Scenario base = shipped(name);
  const auto f = field::make_field(base.world.field);
  Distribution prod;
  for (int seed = 1; seed <= seeds(); ++seed) {
    scenario::Scenario s = base;
    s.seed = static_cast<std::uint64_t>(seed);
    const RunFigures p = product_path(s, *f);
    prod.add(p);
    std::printf("  %s seed %2d: product %5.1f deg %5.1f%% level %.3f max|h| %6.2f final h %6.2f", name.c_str(), seed,
                p.direction_median, 100 * p.within20, p.level_median, p.max_abs_height, p.final_height);
    std::printf("\n");
  }
  prod.print("product path (sim::run_episode)", name);
  return prod;
}

std::size_t runs_within(const Distribution& d, double fraction) {
  return static_cast<std::size_t>(
      std::count_if(d.within.begin(), d.within.end(), [&](double w) { return w >= fraction; }));
}

// Issue 16's target for Sec. 7.4 (Fig. 41, the thesis's +-20 degrees at 5% noise), as `swarm
// reproduce` holds it (thesis/reference.hpp): the median run keeps at least 90% of its second
// half's steps within +-20 degrees with a median error of at most 10 degrees and |z(r_c) - C| below
// 0.3; and the tail, seed by seed, within the tolerances below (measured over 40 seeds on the
// product path, see docs/SCENARIOS.md).
void expect_thesis_tolerances(const std::string& id, const Distribution& d) {
  using thesis::Metric;
  EXPECT_LE(median(d.direction), thesis::check(id, Metric::DirectionErrorDeg).hi);
  EXPECT_GE(median(d.within), thesis::check(id, Metric::WithinTwentyDeg).lo);
  EXPECT_LE(median(d.level), thesis::check(id, Metric::LevelError).hi) << "median |z(r_c) - C|";
}

TEST(SurfaceProductPath, CylinderTracksItsCircleWithinTwentyDegreesOverManySeeds) {
  const Distribution d = measure("thesis-7.4-cylinder");
  expect_thesis_tolerances("7.4-cylinder", d);
  // Measured: every one of 40 runs at least 95.8% within, median error at most 9.6 degrees.
  EXPECT_GE(runs_within(d, 0.9), d.within.size() * 9 / 10) << "runs with at least 90% of their steps within +-20";
  EXPECT_LE(Distribution::q(d.direction, 1.0), 15.0) << "the worst run's median error";
  // The tracked line is a horizontal circle: the centre's height stays bounded (before the fix,
  // runs that swapped the lines of curvature climbed the cylinder to |height| 44).
  EXPECT_LT(Distribution::q(d.height, 1.0), 30.0);
}

TEST(SurfaceProductPath, EllipsoidTracksItsLineOfCurvatureWithinTwentyDegreesOverManySeeds) {
  const Distribution d = measure("thesis-7.4-ellipsoid");
  expect_thesis_tolerances("7.4-ellipsoid", d);
  // Measured: 32 of 40 runs at least 90% within, the worst 74.8%; the worst median error 11.3.
  EXPECT_GE(runs_within(d, 0.9), d.within.size() * 7 / 10) << "runs with at least 90% of their steps within +-20";
  EXPECT_GE(Distribution::q(d.within, 0.0), 0.6) << "the worst run's fraction within +-20";
  EXPECT_LE(Distribution::q(d.direction, 1.0), 15.0) << "the worst run's median error";
}

}  // namespace
