// 3D level-surface curve tracking (Sec. 7.4) on the product path over many seeds: the agent logic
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

#include "swarm/field/field.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm/surface/episode.hpp"
#include "shipped.hpp"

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
RunFigures figures(const std::vector<Vec3>& centres, const std::vector<double>& errors, const field::Field& f, double level) {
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
  o.record_estimates = true;
  const sim::EpisodeResult r = sim::run_episode(s, o);
  std::vector<Vec3> centres;
  std::vector<double> errors;
  msg::Step last = 0;
  for (const auto& e : r.estimate_log) {
    if (e.filter != "surface" || e.state.size() != 10) continue;
    if (!centres.empty() && e.step == last) continue;  // one estimate per step
    last = e.step;
    centres.push_back(e.center);
    errors.push_back(surface::direction_error_deg(surface::true_principal(f, e.center), Vec3(e.state[4], e.state[5], e.state[6])));
  }
  if (const char* t = std::getenv("SWARM_SURFACE_TRACE"); t && std::atoi(t) == static_cast<int>(s.seed))
    for (std::size_t k = 0; k < centres.size(); k += 25) {
      const auto& e = r.estimate_log[k];
      const auto tp = surface::true_principal(f, e.center);
      const Vec3 g(e.gradient);
      std::printf("TRACE %s k %zu err %.1f c %.2f %.2f %.2f z %.2f nerr %.2f k1 %.3f k2 %.3f kg %.3f\n", s.name.c_str(), k, errors[k], e.center.x(), e.center.y(), e.center.z(), e.value,
                  std::acos(std::min(1.0, g.normalized().dot(tp.normal))) * 180 / M_PI, e.state[7], e.state[8], e.state[9]);
    }
  EXPECT_EQ(centres.size(), s.stop.max_steps) << s.name << " seed " << s.seed << ": a step without an estimate";
  return figures(centres, errors, f, s.strategy.surface.level);
}

// The separate episode (surface::run_episode), for comparison.
RunFigures episode(const scenario::Scenario& s, const field::Field& f) {
  const surface::SurfaceEpisode e = surface::run_episode(s, s.seed);
  std::vector<Vec3> centres;
  for (const auto& st : e.steps) centres.push_back(st.centre);
  return figures(centres, e.direction_error, f, s.strategy.surface.level);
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
    std::printf("[measured] %s %s over %zu seeds (second half): median |direction error| %.1f deg (worst %.1f), "
                "within +-20 deg %.1f%% (worst %.1f%%, %zu of %zu runs >= 90%%), median |z(r_c) - C| %.3f, "
                "max |height of r_c| median %.2f (worst %.2f)\n",
                name.c_str(), what, direction.size(), median(direction), q(direction, 1.0), 100 * median(within),
                100 * q(within, 0.0), static_cast<std::size_t>(std::count_if(within.begin(), within.end(), [](double w) { return w >= 0.9; })),
                within.size(), median(level), median(height), q(height, 1.0));
  }
};

int seeds() {
  const char* e = std::getenv("SWARM_SURFACE_SEEDS");
  return e ? std::max(1, std::atoi(e)) : 20;
}

void check(const std::string& name) {
  const scenario::Scenario base = shipped(name);
  const auto f = field::make_field(base.world.field);
  Distribution prod, epi;
  const bool compare = std::getenv("SWARM_SURFACE_EPISODE") != nullptr;
  for (int seed = 1; seed <= seeds(); ++seed) {
    scenario::Scenario s = base;
    s.seed = static_cast<std::uint64_t>(seed);
    const RunFigures p = product_path(s, *f);
    prod.add(p);
    std::printf("  %s seed %2d: product %5.1f deg %5.1f%% level %.3f max|h| %6.2f final h %6.2f", name.c_str(), seed,
                p.direction_median, 100 * p.within20, p.level_median, p.max_abs_height, p.final_height);
    if (compare) {
      const RunFigures e = episode(s, *f);
      epi.add(e);
      std::printf(" | episode %5.1f deg %5.1f%% max|h| %6.2f", e.direction_median, 100 * e.within20, e.max_abs_height);
    }
    std::printf("\n");
  }
  prod.print("product path (sim::run_episode)", name);
  if (compare) epi.print("episode (surface::run_episode)", name);
}

TEST(SurfaceProductPath, MeasureBothShippedScenarios) {
  check("thesis-7.4-cylinder");
  check("thesis-7.4-ellipsoid");
}

}  // namespace
