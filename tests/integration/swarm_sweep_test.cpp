// `swarm sweep` as a user runs it: in-process episodes over many seeds, summarised in one JSON
// object, the same for any number of threads; bad input exits 2 with a message.
#include <gtest/gtest.h>

#include "swarm/scenario/scenario.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm_process.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {
json sweep(const std::vector<std::string>& args, const std::string& name, int* rc) {
  std::vector<std::string> argv = {bin("swarm"), "sweep"};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string dir = fresh_dir(name);
  std::filesystem::create_directories(dir);
  Child c = Child::start(argv, dir + "/out.json");
  *rc = c.wait(300s);
  return json::parse(c.output(), nullptr, false);
}
}  // namespace

TEST(SwarmSweep, SummarisesEveryEpisodeAndGivesTheSameResultsOnOneOrTwoThreads) {
  int rc1 = -1, rc2 = -1;
  const json one =
      sweep({"thesis-6.3.1-r10", "--seeds", "20", "--jobs", "1", "--json", "--quiet", "--episodes"}, "sweep-1", &rc1);
  const json two =
      sweep({"thesis-6.3.1-r10", "--seeds", "20", "--jobs", "2", "--json", "--quiet", "--episodes"}, "sweep-2", &rc2);
  ASSERT_FALSE(one.is_discarded());
  ASSERT_FALSE(two.is_discarded());
  EXPECT_EQ(rc1, 0);
  EXPECT_EQ(rc2, 0);
  EXPECT_EQ(one["episodes"].get<int>(), 20);
  EXPECT_EQ(one["failed"].get<int>(), 0) << one["errors"].dump();
  EXPECT_EQ(one["list"], two["list"]) << "an episode depends only on its seed";
  EXPECT_GT(one["episodes_per_min"].get<double>(), 0.0);
  // Each listed episode is the in-process episode of its seed.
  scenario::Scenario sc = scenario::load_scenario_file(scenario_path("thesis-6.3.1-r10"));
  for (const std::uint64_t seed : {1u, 7u, 20u}) {
    sc.seed = seed;
    const sim::EpisodeResult r = sim::run_episode(sc);
    const json& e = one["list"][seed - 1];
    EXPECT_EQ(e["seed"].get<std::uint64_t>(), seed);
    EXPECT_EQ(e["steps"].get<std::uint64_t>(), r.steps) << "seed " << seed;
    EXPECT_EQ(e["converged"].get<bool>(), r.converged) << "seed " << seed;
  }
  // The summary is the list's: success rate and the median of the steps to the source.
  std::vector<double> steps;
  int converged = 0;
  for (const auto& e : one["list"])
    if (e["converged"].get<bool>()) {
      ++converged;
      steps.push_back(e["steps"].get<double>());
    }
  EXPECT_DOUBLE_EQ(one["success_rate"].get<double>(), converged / 20.0);
  // Computed here, not with core::median: the sweep's median is checked against the definition
  // (the mean of the two middle values of an even sample), not against itself.
  std::sort(steps.begin(), steps.end());
  const double median =
      steps.size() % 2 ? steps[steps.size() / 2] : 0.5 * (steps[steps.size() / 2 - 1] + steps[steps.size() / 2]);
  EXPECT_DOUBLE_EQ(one["steps_to_source"]["median"].get<double>(), median);
}

TEST(SwarmSweep, AnUnknownScenarioOrABadModeExitsTwo) {
  int rc = -1;
  sweep({"no-such-scenario", "--seeds", "3"}, "sweep-bad", &rc);
  EXPECT_EQ(rc, 2);
  sweep({"bowl", "--seeds", "3", "--mode", "threads"}, "sweep-bad-mode", &rc);
  EXPECT_EQ(rc, 2);
  sweep({"bowl", "--seeds", "0"}, "sweep-zero", &rc);
  EXPECT_EQ(rc, 2);
}

// In process there is no DDS participant, so a sweep takes more agents than a domain holds (up to
// 10,000); --mode dds starts real processes and is refused beyond the domain, before anything runs.
TEST(SwarmSweep, InProcessItSweepsMoreAgentsThanADomainHoldsAndOverDdsItRefusesThem) {
  int rc = -1;
  const json big =
      sweep({"bowl", "--agents", "1000", "--seeds", "2", "--max-steps", "10", "--json", "--quiet", "--episodes"},
            "sweep-1000", &rc);
  ASSERT_FALSE(big.is_discarded());
  EXPECT_EQ(rc, 0) << big.dump();
  EXPECT_EQ(big["failed"].get<int>(), 0) << big.dump();
  ASSERT_EQ(big["list"].size(), 2u) << big.dump();
  for (const auto& e : big["list"]) EXPECT_EQ(e["steps"].get<int>(), 10) << e.dump();
  const json over = sweep({"bowl", "--agents", "10001", "--seeds", "1", "--json"}, "sweep-10001", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(over.dump().find("must be in [1, 10000] in process, got 10001"), std::string::npos) << over.dump();
  const json dds =
      sweep({"bowl", "--agents", "1000", "--seeds", "1", "--mode", "dds", "--json"}, "sweep-dds-1000", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(dds.dump().find("250 DDS participants per domain"), std::string::npos) << dds.dump();
}

TEST(SwarmSweep, ATrackingScenarioReportsItsOwnFigures) {
  int rc = -1;
  const json s = sweep({"thesis-6.4.5-pair", "--seeds", "3", "--json", "--quiet"}, "sweep-track", &rc);
  ASSERT_FALSE(s.is_discarded());
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(s["failed"].get<int>(), 0) << s["errors"].dump();
  EXPECT_EQ(s["final_distance"]["n"].get<int>(), 3);
  EXPECT_EQ(s["estimate_error"]["n"].get<int>(), 3);
}

TEST(SwarmSweep, ATrackingScenarioAlsoSweepsAsRealRuns) {
  int rc = -1;
  const std::string runs = fresh_dir("sweep-track-dds-runs");
  const json s = sweep({"thesis-6.4.5-pair", "--seeds", "2", "--mode", "dds", "--json", "--quiet", "--runs-dir", runs},
                       "sweep-track-dds", &rc);
  ASSERT_FALSE(s.is_discarded());
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(s["failed"].get<int>(), 0) << s["errors"].dump();
  EXPECT_EQ(s["mode"], "dds");
  EXPECT_EQ(s["final_distance"]["n"].get<int>(), 2);
  EXPECT_GT(s["final_distance"]["median"].get<double>(), 0.0);
  for (const char* seed : {"1", "2"})  // each run's folder, with its report
    EXPECT_TRUE(
        std::filesystem::exists(runs + "/thesis-6.4.5-pair-s" + std::string(seed) + "/report/tracking_paths.png"));
  sweep({"thesis-6.4.5-pair", "--seeds", "1", "--mode", "dds", "--picture", runs + "/pics"}, "sweep-track-dds-pic",
        &rc);
  EXPECT_EQ(rc, 2) << "--picture draws in-process episodes only";
}
