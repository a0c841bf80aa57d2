// The shipped Sec. 6.4.5 scenarios on the product path: the agents' drivers on the in-memory bus
// (swarm_sim), their published estimates read into a tracking episode as a recorded run's are.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "swarm/core/quantile.hpp"
#include "swarm/report/mission_record.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm/thesis/reference.hpp"
#include "swarm/tracking/episode.hpp"

namespace swarm::tracking {
namespace {

scenario::Scenario shipped(const std::string& name) {
  return scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

TrackEpisode run_episode(scenario::Scenario s, std::uint64_t seed) {
  s.seed = seed;
  auto e = report::tracking_episode(report::mission_record(sim::run_episode(s)), &s.strategy.track);
  if (!e) throw std::runtime_error("seed " + std::to_string(seed) + ": the run published no tracking estimate");
  return *e;
}

double median(const std::vector<double>& v) { return core::median(v).value_or(0.0); }

double mean_over(const std::vector<double>& v, std::size_t from, std::size_t to) {
  return std::accumulate(v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(to), 0.0) /
         static_cast<double>(to - from);
}

constexpr int kSeeds = 9;

TEST(TrackingEpisode, IsDeterministicForASeedAndDiffersAcrossSeeds) {
  const auto s = shipped("thesis-6.4.5-switching");
  const auto a = run_episode(s, 3), b = run_episode(s, 3), c = run_episode(s, 4);
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_EQ(a.merge_steps, b.merge_steps);
  EXPECT_NE(a.position_error, c.position_error);
}

// Fig. 30 / 31: pair and four-agent group close in and the distance settles; four agents
// estimate better than two.
TEST(TrackingScenarios, PairAndFourCloseInAndFourEstimatesBetter) {
  std::vector<double> err2, err4, d2, d4, drift2, drift4;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const auto e2 = run_episode(shipped("thesis-6.4.5-pair"), static_cast<std::uint64_t>(seed));
    const auto e4 = run_episode(shipped("thesis-6.4.5-four"), static_cast<std::uint64_t>(seed));
    const std::size_t n = e2.distance.size();
    err2.push_back(mean_over(e2.position_error, n / 2, n));
    err4.push_back(mean_over(e4.position_error, n / 2, n));
    d2.push_back(e2.distance.back());
    d4.push_back(e4.distance.back());
    drift2.push_back(std::abs(mean_over(e2.distance, n - 50, n) - mean_over(e2.distance, n - 150, n - 100)));
    drift4.push_back(std::abs(mean_over(e4.distance, n - 50, n) - mean_over(e4.distance, n - 150, n - 100)));
    EXPECT_LT(e2.distance.back(), e2.distance.front());
    EXPECT_LT(e4.distance.back(), e4.distance.front());
  }
  std::printf("[measured] pair: median late position error %.3f, final distance %.3f, distance drift %.3f\n",
              median(err2), median(d2), median(drift2));
  std::printf("[measured] four: median late position error %.3f, final distance %.3f, distance drift %.3f\n",
              median(err4), median(d4), median(drift4));
  EXPECT_LT(median(err4), median(err2));
  EXPECT_LT(median(err4), 1.0);
}

// Fig. 32-34: two pairs merge into one group of four; afterwards the speed estimate approaches
// 0.1 and the distance converges.
TEST(TrackingScenarios, SwitchingPairsMergeIntoFourAndTheDistanceConverges) {
  std::vector<double> merge_step, speed, drift, dist;
  int merged = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const auto e = run_episode(shipped("thesis-6.4.5-switching"), static_cast<std::uint64_t>(seed));
    if (e.merge_steps.empty()) continue;
    ++merged;
    EXPECT_EQ(e.merge_steps.size(), 1u);
    merge_step.push_back(static_cast<double>(e.merge_steps.front()));
    EXPECT_EQ(e.steps.back().groups.size(), 1u);
    EXPECT_EQ(e.steps.back().groups.front().members.size(), 4u);
    const std::size_t n = e.distance.size();
    speed.push_back(mean_over(e.speed_estimate, n - 100, n));
    drift.push_back(std::abs(mean_over(e.distance, n - 50, n) - mean_over(e.distance, n - 150, n - 100)));
    dist.push_back(e.distance.back());
  }
  std::printf(
      "[measured] switching: merged in %d/%d seeds, median merge step %.0f, late speed estimate %.3f, "
      "final distance %.3f, distance drift over the last 150 steps %.3f\n",
      merged, kSeeds, median(merge_step), median(speed), median(dist), median(drift));
  EXPECT_GE(merged, kSeeds * 2 / 3);
  // Fig. 33: the speed estimate approaches the target's 0.1 (thesis/reference.hpp).
  const auto& fig33 = thesis::check("6.4.5-switching", thesis::Metric::EstimatedSpeed);
  EXPECT_GE(median(speed), fig33.lo);
  EXPECT_LE(median(speed), fig33.hi);
  EXPECT_LT(median(drift), 0.1);
}

}  // namespace
}  // namespace swarm::tracking
