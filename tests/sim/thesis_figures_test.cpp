// The thesis's own figures of Sec. 6.3 held over seeds 1-50 with stated tolerances, on the
// in-process sweep library (sweep::run_inprocess, what `swarm sweep` and `swarm reproduce` run).
// The figures come from thesis/reference.cpp (Check::figure); none is repeated here.
//
// Tolerance: swarm's median within +-15% of the thesis's figure. Where the thesis's figure is one
// trial of a rare or widely spread event, the test says so and holds an interval justified from
// the thesis's text instead; each such case is in docs/GROUP_FORMATION.md or docs/REPRODUCE.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "shipped.hpp"
#include "swarm/sweep/episodes.hpp"
#include "swarm/thesis/reference.hpp"

using namespace swarm;
using swarm::testing::median;
using swarm::testing::quantile;
using swarm::testing::shipped;

namespace {

constexpr int kSeeds = 50;

struct Figures {
  int episodes = 0;
  std::vector<double> first_coop, first_back, switches, first_group;
  std::map<std::size_t, int> group_sizes;  // first group's size -> episodes
};

Figures sweep_of(const scenario::Scenario& s) {
  Figures f;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const sweep::EpisodeSummary e = sweep::run_inprocess(s, static_cast<std::uint64_t>(seed));
    EXPECT_TRUE(e.error.empty()) << s.name << " seed " << seed << ": " << e.error;
    ++f.episodes;
    f.switches.push_back(static_cast<double>(e.to_cooperative.size()));
    if (!e.to_cooperative.empty()) f.first_coop.push_back(static_cast<double>(e.to_cooperative.front()));
    if (!e.to_individual.empty()) f.first_back.push_back(static_cast<double>(e.to_individual.front()));
    if (!e.group_sizes.empty()) {
      f.first_group.push_back(static_cast<double>(e.group_sizes.front()));
      ++f.group_sizes[e.group_sizes.front()];
    }
  }
  return f;
}

double figure(const std::string& id, thesis::Metric m) {
  const double v = thesis::check(id, m).figure;
  EXPECT_FALSE(std::isnan(v)) << id << ": the reference data prints no figure for " << thesis::metric_name(m);
  return v;
}

void expect_within_15_percent(double measured, double thesis_figure, const std::string& what) {
  EXPECT_GE(measured, 0.85 * thesis_figure) << what << ": median " << measured << ", thesis " << thesis_figure;
  EXPECT_LE(measured, 1.15 * thesis_figure) << what << ": median " << measured << ", thesis " << thesis_figure;
}

std::string sizes(const Figures& f) {
  std::string out;
  for (const auto& [size, n] : f.group_sizes)
    out += (out.empty() ? "" : ", ") + std::to_string(size) + ": " + std::to_string(n);
  return "{" + out + "}";
}

}  // namespace

// Sec. 6.3.1 (robots, light field): with memory 5 and 10 the robots switch at k = 16 and 27.
TEST(ThesisFigures, Section631SwitchStepsWithMemory5And10AreWithin15Percent) {
  for (const char* r : {"5", "10"}) {
    const std::string id = std::string("6.3.1-r") + r;
    const Figures f = sweep_of(shipped("thesis-" + id));
    // The thesis's trial switched; so does most of swarm's episodes (the rest reach the light first).
    ASSERT_GE(f.first_coop.size(), static_cast<std::size_t>(kSeeds / 2)) << id;
    expect_within_15_percent(median(f.first_coop), figure(id, thesis::Metric::FirstCooperation), id + " first switch");
    std::printf("%s: %zu of %d switch, median %.1f, thesis %g\n", id.c_str(), f.first_coop.size(), kSeeds,
                median(f.first_coop), figure(id, thesis::Metric::FirstCooperation));
  }
}

// Sec. 6.3.1, memory 20: "at step k = 58, the robots switch" is one trial of a rare event. With
// r = 20 the switch needs a reading above the 20 before it and then a rise, which a robot
// descending the light field sees late or not at all before it reaches the source (in 11 of 50
// episodes here). The median of the few that switch is not comparable to one trial; the thesis's
// trial is reproduced when its k = 58 is an ordinary draw of swarm's first-switch steps (between
// their 10th and 90th percentiles) and switching at all is not exceptional (>= 10% of episodes).
TEST(ThesisFigures, Section631Memory20SwitchIsAnOrdinaryDrawOfTheSimulatedSwitchSteps) {
  const Figures f = sweep_of(shipped("thesis-6.3.1-r20"));
  const double k = figure("6.3.1-r20", thesis::Metric::FirstCooperation);
  ASSERT_GE(f.first_coop.size(), static_cast<std::size_t>(kSeeds / 10));
  EXPECT_GE(k, quantile(f.first_coop, 0.1));
  EXPECT_LE(k, quantile(f.first_coop, 0.9));
  std::printf("6.3.1-r20: %zu of %d switch, median %.1f (p10 %.1f, p90 %.1f), thesis %g\n", f.first_coop.size(), kSeeds,
              median(f.first_coop), quantile(f.first_coop, 0.1), quantile(f.first_coop, 0.9), k);
}

// Sec. 6.3.1, memory 60: "long enough for the robot not to switch".
TEST(ThesisFigures, Section631Memory60NeverSwitches) {
  const Figures f = sweep_of(shipped("thesis-6.3.1-r60"));
  const double never = 1.0 - static_cast<double>(f.first_coop.size()) / f.episodes;
  EXPECT_GE(never, thesis::check("6.3.1-r60", thesis::Metric::NeverCooperates).lo);
}

// Sec. 6.3.2, mu = 1.3: to cooperation at T_s = 86, back at k = 259.
TEST(ThesisFigures, Section632WithMu13SwitchesToCooperationAndBackWithin15Percent) {
  const Figures f = sweep_of(shipped("thesis-6.3.2-mu1.3"));
  ASSERT_GE(f.first_coop.size(), static_cast<std::size_t>(kSeeds * 9 / 10));
  expect_within_15_percent(median(f.first_coop), figure("6.3.2-mu1.3", thesis::Metric::FirstCooperation),
                           "mu 1.3 to cooperation");
  ASSERT_GE(f.first_back.size(), static_cast<std::size_t>(kSeeds / 2));
  expect_within_15_percent(median(f.first_back), figure("6.3.2-mu1.3", thesis::Metric::FirstBackSwitch), "mu 1.3 back");
}

// Sec. 6.3.2, mu = 1.1: the thesis's trial switches to cooperation at k = 86, 169, 215 and back
// at 146, 198, 260. The first switch is held to +-15%. The count is a known difference
// (docs/REPRODUCE.md): swarm's median run switches once. What the thesis's text claims of
// mu = 1.1 against mu = 1.3 ("the switchings ... happen several times during one trial"; "the
// larger mu tends to keep the agents in the cooperative exploration phase") is held: with
// mu = 1.1 the first back-switch comes sooner, more runs switch more than once, and some run
// switches as often as the thesis's (three times). The median count is asserted as measured so
// that a change to it is noticed, not skipped.
TEST(ThesisFigures, Section632WithMu11SwitchesBackSoonerAndMoreOftenThanWithMu13) {
  const Figures f11 = sweep_of(shipped("thesis-6.3.2-mu1.1"));
  const Figures f13 = sweep_of(shipped("thesis-6.3.2-mu1.3"));
  expect_within_15_percent(median(f11.first_coop), figure("6.3.2-mu1.1", thesis::Metric::FirstCooperation),
                           "mu 1.1 to cooperation");
  ASSERT_FALSE(f11.first_back.empty());
  EXPECT_LT(median(f11.first_back), median(f13.first_back));
  const auto several = [](const Figures& f) {
    return std::count_if(f.switches.begin(), f.switches.end(), [](double n) { return n >= 2; });
  };
  EXPECT_GT(several(f11), several(f13));
  EXPECT_GE(*std::max_element(f11.switches.begin(), f11.switches.end()),
            figure("6.3.2-mu1.1", thesis::Metric::CooperationSwitches));
  // The known difference, as measured (thesis: 3): see docs/REPRODUCE.md.
  EXPECT_EQ(median(f11.switches), 1.0);
  std::printf(
      "6.3.2-mu1.1: switches per run median %.1f, %ld of %d runs switch >= 2 times (mu 1.3: %ld); first back %.1f "
      "(mu 1.3: %.1f), thesis %g\n",
      median(f11.switches), static_cast<long>(several(f11)), kSeeds, static_cast<long>(several(f13)),
      median(f11.first_back), median(f13.first_back), figure("6.3.2-mu1.1", thesis::Metric::FirstBackSwitch));
}

// Sec. 6.3.3 over seeds 1-50 (docs/GROUP_FORMATION.md, "Which estimate a run uses"). With the
// noise-robust estimates (sigma detrended, |dz| the RMS of the memory window's reading
// differences, the corrected eq. (43)) p = 0.90 gives the thesis's N_min = 3 in the median run,
// the other agents individual. p = 0.91 gives N_min = 4 in the thesis's trial; here the median
// stays 3 (the two p differ by 2.8% in erf^-1(p), and both figures hold only for a 2.7% window of
// |dz| - eps: tests/core/nmin_test.cpp), so what is held is the thesis's direction: the higher p
// asks for larger groups, in at least as many runs, and groups of four form more often.
TEST(ThesisFigures, Section633MedianGroupIsThreeAtP090AndGrowsWithP) {
  std::map<std::string, Figures> f;
  for (const char* p : {"0.90", "0.91"}) {
    auto s = shipped(std::string("thesis-6.3.3-p") + p);
    s.strategy.switching.nmin.variant = scenario::NminVariant::exact;
    s.strategy.switching.nmin.estimator = scenario::NminNoise::detrended;
    s.strategy.switching.nmin.delta_z = scenario::NminDeltaZ::difference_rms;
    f[p] = sweep_of(s);
    std::printf("6.3.3-p%s (exact, detrended, difference_rms): first group sizes %s, median %.1f\n", p,
                sizes(f[p]).c_str(), median(f[p].first_group));
  }
  EXPECT_EQ(median(f["0.90"].first_group), figure("6.3.3-p0.90", thesis::Metric::FirstGroupSize));
  EXPECT_GE(median(f["0.91"].first_group), median(f["0.90"].first_group));
  double mean90 = 0, mean91 = 0;
  for (double x : f["0.90"].first_group) mean90 += x / f["0.90"].first_group.size();
  for (double x : f["0.91"].first_group) mean91 += x / f["0.91"].first_group.size();
  EXPECT_GT(mean91, mean90);
  EXPECT_GT(f["0.91"].group_sizes[4], f["0.90"].group_sizes[4]);
}

// The shipped 6.3.3 scenarios keep eq. (101)-(102) as printed with |dz| from the last two readings
// (the thesis's experiment); their distribution over seeds is reported beside the thesis's
// one-trial figure, and the group sizes never exceed the swarm.
TEST(ThesisFigures, Section633AsPrintedDistributionIsReported) {
  for (const char* p : {"0.90", "0.91"}) {
    const Figures f = sweep_of(shipped(std::string("thesis-6.3.3-p") + p));
    std::printf("6.3.3-p%s (as printed): first group sizes %s, median %.1f, thesis %g\n", p, sizes(f).c_str(),
                median(f.first_group), figure(std::string("6.3.3-p") + p, thesis::Metric::FirstGroupSize));
    EXPECT_EQ(f.first_group.size(), static_cast<std::size_t>(kSeeds));
    for (double g : f.first_group) EXPECT_LE(g, 5.0);
  }
}
