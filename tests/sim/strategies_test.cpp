// Every strategy of the agent logic, run in one process by swarm_sim with the group protocol on
// the in-memory bus: the shipped thesis scenarios over 50 seeds (the table of issue 9's note is
// printed), and the behaviour the thesis describes for each.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "shipped.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm/thesis/reference.hpp"

using namespace swarm;
using swarm::testing::median;
using swarm::testing::shipped;

namespace {

constexpr int kSeeds = 50;
// "Reaches the source" (thesis/reference.hpp): the fraction of episodes swarm reproduce holds
// every source-seeking experiment to, as a count of kSeeds.
int must_reach(const std::string& scenario) {
  const auto* e = thesis::by_scenario(scenario);
  const double rate = thesis::check(e ? e->id : "5.4-pair", thesis::Metric::SuccessRate).lo;
  return static_cast<int>(std::ceil(rate * kSeeds - 1e-9));
}

// The first committed group's N_min and size (0 when none formed).
std::pair<std::uint32_t, std::size_t> first_group(const sim::EpisodeResult& r) {
  for (const auto& g : r.groups)
    if (g.kind == "committed") return {g.n_min, g.members.size()};
  return {0, 0};
}

struct Sweep {
  int converged = 0;
  std::vector<double> steps, to_coop, back, n_min, group;
};

Sweep sweep(scenario::Scenario s, int seeds = kSeeds) {
  Sweep out;
  for (int seed = 1; seed <= seeds; ++seed) {
    s.seed = static_cast<std::uint64_t>(seed);
    const sim::EpisodeResult r = sim::run_episode(s, {false});
    out.converged += r.converged;
    if (r.converged) out.steps.push_back(static_cast<double>(r.steps));
    if (const auto c = sim::cooperation_steps(r); !c.empty()) out.to_coop.push_back(static_cast<double>(c.front()));
    if (const auto b = sim::back_switch_steps(r); !b.empty()) out.back.push_back(static_cast<double>(b.front()));
    if (const auto [n, size] = first_group(r); size > 0) {
      out.n_min.push_back(n);
      out.group.push_back(static_cast<double>(size));
    }
  }
  std::printf("| %-20s | %2d/%d | steps %6.1f | to-coop %6.1f (%zu) | back %6.1f (%zu) | N_min %4.1f | group %4.1f |\n",
              s.name.c_str(), out.converged, seeds, median(out.steps), median(out.to_coop), out.to_coop.size(),
              median(out.back), out.back.size(), median(out.n_min), median(out.group));
  return out;
}

}  // namespace

class ShippedThesisScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedThesisScenario, ReachesTheSourceInAtLeast95PercentOf50Seeds) {
  EXPECT_GE(sweep(shipped(GetParam())).converged, must_reach(GetParam()));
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

int successes(scenario::Scenario s) {
  int ok = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    s.seed = static_cast<std::uint64_t>(seed);
    ok += sim::run_episode(s, {false}).converged;
  }
  return ok;
}

TEST(CooperativeStrategy, AGroupFromTheFirstStepReachesTheLightInAtLeast95PercentOf50Seeds) {
  auto s = shipped("thesis-6.3.1-r5");
  s.strategy.type = scenario::StrategyType::cooperative;
  EXPECT_GE(successes(s), must_reach("thesis-6.3.1-r5"));
  s.strategy.switching.filter = scenario::Filter::kalman;
  EXPECT_GE(successes(s), must_reach("thesis-6.3.1-r5"));
}

TEST(FishRigid, TheRigidSchoolReachesTheBowlMinimumInAtLeast95PercentOf50Seeds) {
  auto s = shipped("thesis-5.4-eight");
  s.strategy.type = scenario::StrategyType::fish_rigid;
  s.strategy.fish.kd = 1.0;
  EXPECT_GE(successes(s), must_reach("thesis-5.4-eight"));
}

// Sec. 6.3.3 / Alg. 6.3.1: the shipped trial (seed 45) asks for help at k = 8 and gets exactly
// one group of N_min, 3 at p = 0.90 and 4 at p = 0.91; every other agent stays individual to the
// end, and the group reaches the light.
void expect_one_group_of(const char* name, std::uint32_t n_min) {
  const sim::EpisodeResult r = sim::run_episode(shipped(name), {false});
  EXPECT_TRUE(r.converged) << name;
  std::vector<const sim::GroupRecord*> committed;
  for (const auto& g : r.groups)
    if (g.kind == "committed") committed.push_back(&g);
  ASSERT_EQ(committed.size(), 1u) << name;
  EXPECT_EQ(committed[0]->n_min, n_min) << committed[0]->reason;
  // The reason names the formula and both estimators the scenario chose.
  EXPECT_NE(committed[0]->reason.find("eq. (102) thesis, sigma sample_variance_eq46, |dz| reading_difference"),
            std::string::npos)
      << committed[0]->reason;
  EXPECT_EQ(committed[0]->members.size(), n_min);
  const auto& members = committed[0]->members;
  for (const auto& w : r.switches) {
    const bool member = std::find(members.begin(), members.end(), w.agent_id) != members.end();
    if (!member) ADD_FAILURE() << "agent " << w.agent_id << " outside the group switched at step " << w.step;
  }
  const auto coop = sim::cooperation_steps(r);
  ASSERT_FALSE(coop.empty());
  EXPECT_LE(coop.front(), 10u);  // the request at k = 8, the group committed and moving by k = 10
}

TEST(SelfOrganisation, TheThesisTrialAtP090FormsOneGroupOfThreeAndTwoAgentsStayIndividual) {
  expect_one_group_of("thesis-6.3.3-p0.90", 3);
}

TEST(SelfOrganisation, TheSameTrialAtP091FormsOneGroupOfFour) { expect_one_group_of("thesis-6.3.3-p0.91", 4); }

TEST(SelfOrganisation, AnInfeasibleNminGathersEveryAgentAndSaysWhy) {
  // The same trial with |dz| from step x |grad z|: no 5 cm step changes the field enough for
  // eq. (102), so the requester gathers every agent (Alg. 4.4.4, "if N < N_min").
  auto s = shipped("thesis-6.3.3-p0.90");
  s.strategy.switching.nmin.delta_z = scenario::NminDeltaZ::step_gradient;
  const sim::EpisodeResult r = sim::run_episode(s, {false});
  const auto g = std::find_if(r.groups.begin(), r.groups.end(), [](const auto& x) { return x.kind == "committed"; });
  ASSERT_NE(g, r.groups.end());
  EXPECT_EQ(g->members.size(), 5u);
  EXPECT_NE(g->reason.find("not feasible"), std::string::npos) << g->reason;
}
