// The thesis's reference results (thesis/reference.hpp) are complete and usable: every experiment
// names a shipped scenario that loads, every check a range that can pass, every figure a picture
// the report library draws; and `swarm reproduce`'s selection and progress texts.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "swarm/reproduce/reproduce.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/thesis/reference.hpp"

using namespace swarm;

namespace {
std::string scenario_file(const std::string& name) {
  return std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}
}  // namespace

TEST(ThesisReference, CoversEveryThesisExperimentOfTheIssueWithAShippedScenario) {
  std::set<std::string> ids;
  for (const auto& e : thesis::experiments()) {
    ids.insert(e.id);
    EXPECT_NO_THROW((void)scenario::load_scenario_file(scenario_file(e.scenario))) << e.scenario;
    EXPECT_EQ(thesis::by_scenario(e.scenario), &e);
    EXPECT_EQ(e.id.rfind(e.section, 0), 0u) << e.id << " starts with its section";
  }
  for (const char* id :
       {"5.4-pair", "6.3.1-r5", "6.3.1-r10", "6.3.1-r20", "6.3.1-r60", "6.3.2-mu1.3", "6.3.2-mu1.1", "6.3.3-p0.90",
        "6.3.3-p0.91", "6.4.5-pair", "6.4.5-four", "6.4.5-switching", "7.4-cylinder", "7.4-ellipsoid"})
    EXPECT_TRUE(ids.count(id)) << id;
}

TEST(ThesisReference, EveryCheckHasARangeThatCanPassAndSaysWhatTheThesisReports) {
  for (const auto& e : thesis::experiments()) {
    EXPECT_FALSE(e.checks.empty()) << e.id;
    for (const auto& c : e.checks) {
      EXPECT_FALSE(c.thesis.empty()) << e.id;
      EXPECT_LE(c.lo, c.hi) << e.id << " " << thesis::metric_name(c.metric);
      if (!c.informational) {
        EXPECT_TRUE(std::isfinite(c.lo) || std::isfinite(c.hi)) << e.id << ": a held check has a bound";
        EXPECT_TRUE(thesis::passes(c, std::isfinite(c.lo) ? c.lo : c.hi));
      }
      if (thesis::is_rate(c.metric)) {
        EXPECT_LE(c.hi, 1.0) << e.id;
      }
    }
  }
  EXPECT_FALSE(thesis::passes(thesis::check("6.3.3-p0.90", thesis::Metric::FirstGroupSize, thesis::Source::Run), 5.0));
  EXPECT_THROW((void)thesis::check("6.3.1-r5", thesis::Metric::MergedRate), std::out_of_range);
}

TEST(ThesisReference, EveryFigureIsAPictureOfTheReportLibraryForThatKindOfRun) {
  const std::set<std::string> plain = {"trajectories", "readings", "covariance", "snr", "spacing"};
  const std::set<std::string> track = {"tracking_paths", "tracking_distance", "tracking_speed"};
  const std::set<std::string> surface = {"surface_views", "surface_value", "surface_direction",
                                         "trajectories",  "readings",      "covariance"};
  for (const auto& e : thesis::experiments()) {
    EXPECT_FALSE(e.figures.empty()) << e.id;
    const auto type = scenario::load_scenario_file(scenario_file(e.scenario)).strategy.type;
    const auto& names = type == scenario::StrategyType::track_bearing   ? track
                        : type == scenario::StrategyType::surface_curve ? surface
                                                                        : plain;
    for (const auto& f : e.figures) {
      EXPECT_TRUE(names.count(f.picture)) << e.id << ": " << f.picture;
      EXPECT_EQ(f.thesis.rfind("Fig. ", 0), 0u) << e.id;
      EXPECT_FALSE(f.caption.empty());
    }
  }
}

TEST(ReproduceSelection, TakesSectionsExperimentsAndScenarioNamesInTheThesissOrder) {
  EXPECT_EQ(reproduce::select({}).size(), thesis::experiments().size());
  const auto two = reproduce::select({"6.3.2"});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0]->id, "6.3.2-mu1.3");
  EXPECT_EQ(two[1]->id, "6.3.2-mu1.1");
  const auto mixed = reproduce::select({"7.4-ellipsoid", "thesis-6.3.1-r5"});
  ASSERT_EQ(mixed.size(), 2u);
  EXPECT_EQ(mixed[0]->id, "6.3.1-r5");
  EXPECT_EQ(mixed[1]->id, "7.4-ellipsoid");
}

TEST(ReproduceSelection, RefusesAnEntryThatSelectsNothingAndListsTheValidOnes) {
  try {
    (void)reproduce::select({"6.3.2", "6.9"});
    FAIL() << "6.9 selected something";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--only 6.9"), std::string::npos) << m;
    EXPECT_NE(m.find("6.4.5"), std::string::npos) << m;
    EXPECT_NE(m.find("7.4-cylinder"), std::string::npos) << m;
  }
}

TEST(ReproduceProgress, ShowsTheBarThePercentageTheWorkAndTheTimeLeft) {
  reproduce::Progress p;
  p.fraction = 0.5;
  p.elapsed_s = 65;
  p.eta_s = 64;
  p.what = "sweeps: 160/320 episodes";
  EXPECT_EQ(reproduce::progress_line(p, 10), "[#####.....]  50% sweeps: 160/320 episodes, 1:05, about 1:04 left");
  p.eta_s = -1;
  EXPECT_NE(reproduce::progress_line(p, 10).find("estimating"), std::string::npos);
}
