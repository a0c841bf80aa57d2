// A table of bad scenario files (bad_files.hpp): each must be rejected naming the file, the line and the key.
#include <gtest/gtest.h>

#include <ostream>

#include "bad_files.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::scenario {
namespace testdata {
void PrintTo(const BadFile& b, std::ostream* os) { *os << b.name; }
}  // namespace testdata
namespace {

using testdata::BadFile;
using testdata::kBadFiles;

class BadScenarioFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadScenarioFile, IsRejectedNamingFileLineAndKey) {
  const BadFile& bad = GetParam();
  try {
    (void)parse_scenario(bad.yaml, "bad.yaml");
    FAIL() << "accepted:\n" << bad.yaml;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.key(), bad.key) << e.what();
    EXPECT_EQ(e.line(), bad.line) << e.what();
    const std::string prefix = "bad.yaml:" + std::to_string(bad.line) + ": " + bad.key + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    EXPECT_NE(e.message().find(bad.says), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Scenario, BadScenarioFile, ::testing::ValuesIn(kBadFiles),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Scenario, TheLargestRangesARunCanExecuteAreAccepted) {
  const Scenario s = parse_scenario(
      "field: {kind: bowl}\n"
      "agents: {count: 247, region: {min: [0, 0], max: [1, 1]}}\n"
      "clock: {dt: 60, step_timeout_s: 3600}\n"
      "stop: {max_steps: 10000000}\n"
      "latency: {kind: constant, ms: 60000, steps: 100000}\n",
      "edge.yaml");
  EXPECT_EQ(s.agents.count, kMaxAgents);
  EXPECT_EQ(kMaxAgents + kProcessesBesideAgents, kMaxParticipantsPerDomain);
  EXPECT_EQ(s.clock.dt, kMaxDt);
  EXPECT_EQ(s.stop.max_steps, kMaxSteps);
}

TEST(Scenario, ALeadingDocumentMarkerIsOneDocument) {
  EXPECT_NO_THROW((void)parse_scenario("---\nfield: {kind: bowl}\nagents: {positions: [[0, 0]]}\n", "one.yaml"));
}

// yaml-cpp 0.7's LoadAll never returns on these (it allocates a null document per turn); the
// loader reads at most two documents and names the place. Found by the scenario fuzzer
// (fuzz/scenario_fuzzer.cpp).
TEST(Scenario, MalformedYamlThatYamlCppLoopsOnIsRejectedNotHung) {
  for (const char* text : {",\n", ",eed: 1\nagents: {positions: [[0, 0]]}\n"}) {
    try {
      (void)parse_scenario(text, "bad.yaml");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.key(), "(yaml)") << e.what();
      EXPECT_EQ(e.line(), 1) << e.what();
      EXPECT_NE(e.message().find("malformed YAML"), std::string::npos) << e.what();
    }
  }
}

TEST(Scenario, AnEmptyFileIsRejected) {
  EXPECT_THROW((void)parse_scenario("", "empty.yaml"), ScenarioError);
  EXPECT_THROW((void)parse_scenario("# only a comment\n", "empty.yaml"), ScenarioError);
}

}  // namespace
}  // namespace swarm::scenario
