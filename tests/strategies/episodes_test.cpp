// Every shipped thesis scenario, 50 seeds in the reference driver: the strategy reaches the source
// in at least 95% of them; the medians are printed (the table of the note).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cctype>
#include <string>
#include <vector>

#include "reference_driver.hpp"

namespace swarm::strategies::testing {
namespace {

constexpr int kSeeds = 50;

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Summary {
  int converged = 0;
  double steps = 0, first_switch = -1, first_back = -1, switches = 0, group = 0, n_min = 0, pair_error = 0;
};

Summary sweep(const std::string& name) {
  const auto s = name.find('/') != std::string::npos ? scenario::load_scenario_file(name) : shipped(name);
  std::vector<double> steps, sw, back, nsw, group, nmin, pair;
  Summary out;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const EpisodeResult r = run_episode(s, static_cast<std::uint64_t>(seed));
    out.converged += r.converged;
    if (r.converged) steps.push_back(static_cast<double>(r.steps));
    if (!r.to_cooperative.empty()) sw.push_back(static_cast<double>(r.to_cooperative.front()));
    if (!r.to_individual.empty()) back.push_back(static_cast<double>(r.to_individual.front()));
    nsw.push_back(static_cast<double>(r.to_cooperative.size()));
    group.push_back(r.group_size);
    nmin.push_back(r.n_min);
    pair.push_back(r.max_pair_error);
  }
  out.steps = median(steps);
  out.first_switch = median(sw);
  out.first_back = median(back);
  out.switches = median(nsw);
  out.group = median(group);
  out.n_min = median(nmin);
  out.pair_error = median(pair);
  std::printf("| %-20s | %3d/%d | steps %6.1f | to-coop %6.1f (%zu runs) | back %6.1f (%zu runs) | switches %4.1f | group %3.1f | N_min %3.1f | pair err %.3f |\n",
              name.c_str(), out.converged, kSeeds, out.steps, out.first_switch, sw.size(), out.first_back, back.size(),
              out.switches, out.group, out.n_min, out.pair_error);
  return out;
}

// For tuning a scenario file by hand: SWARM_STRATEGIES_SWEEP=path/to.yaml strategies_tests.
TEST(StrategiesSweep, OfTheFileNamedInTheEnvironment) {
  const char* f = std::getenv("SWARM_STRATEGIES_SWEEP");
  if (!f) GTEST_SKIP() << "set SWARM_STRATEGIES_SWEEP=FILE.yaml";
  (void)sweep(f);
}

int successes(const scenario::Scenario& s) {
  int ok = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) ok += run_episode(s, static_cast<std::uint64_t>(seed)).converged;
  return ok;
}

TEST(CooperativeStrategy, AGroupFromTheFirstStepReachesTheLightInAtLeast95PercentOf50Seeds) {
  auto s = shipped("thesis-6.3.1-r5");
  s.strategy.type = "cooperative";
  EXPECT_GE(successes(s), 48);
  s.strategy.switching.filter = "kalman";
  EXPECT_GE(successes(s), 48);
}

TEST(FishRigid, TheRigidSchoolReachesTheBowlMinimumInAtLeast95PercentOf50Seeds) {
  auto s = shipped("thesis-5.4-eight");
  s.strategy.type = "fish_rigid";
  s.strategy.fish.kd = 1.0;
  EXPECT_GE(successes(s), 48);
}

class ShippedThesisScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedThesisScenario, ReachesTheSourceInAtLeast95PercentOf50Seeds) {
  const Summary s = sweep(GetParam());
  EXPECT_GE(s.converged, 48) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Strategies, ShippedThesisScenario,
                         ::testing::Values("thesis-5.4-pair", "thesis-5.4-eight", "thesis-6.3.1-r5", "thesis-6.3.1-r10",
                                           "thesis-6.3.1-r20", "thesis-6.3.1-r60", "thesis-6.3.2-mu1.3",
                                           "thesis-6.3.2-mu1.1", "thesis-6.3.3-p0.90", "thesis-6.3.3-p0.91"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace swarm::strategies::testing
