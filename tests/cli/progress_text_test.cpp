// What `swarm run` prints while its agents start, once they have ended, and in its summary.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "swarm/launcher/run.hpp"

using swarm::launcher::AgentEnds;
using swarm::launcher::final_agents_text;
using swarm::launcher::format_summary;
using swarm::launcher::startup_progress;

TEST(Progress, StartUpShowsDiscoveredOfTotalAndAnEstimateOfTheTimeLeft) {
  EXPECT_EQ(startup_progress(0, 48, 0.4), "starting agents: 0/48 discovered, 0.4 s");
  EXPECT_EQ(startup_progress(12, 48, 3.0), "starting agents: 12/48 discovered, 3.0 s, about 9 s left");
  EXPECT_EQ(startup_progress(48, 48, 12.0), "starting agents: 48/48 discovered, 12.0 s");
}

TEST(Progress, TheLastLineShowsHowTheAgentsEndedNotZeroAlive) {
  EXPECT_EQ(final_agents_text(AgentEnds{3, 0, 0}, 3), "agents 3/3 finished");
  EXPECT_EQ(final_agents_text(AgentEnds{2, 1, 0}, 3), "agents 2/3 finished, 1 failed");
  EXPECT_EQ(final_agents_text(AgentEnds{0, 0, 3}, 500), "agents 0/500 finished, 3 stopped, 497 never started");
}

namespace {
nlohmann::json interrupted_summary(int started, int total) {
  nlohmann::json agents = nlohmann::json::array();
  for (int i = 0; i < total; ++i) {
    nlohmann::json a = {{"id", i},
                        {"pid", i < started ? 1000 + i : 0},
                        {"mode", "unknown"},
                        {"end", "no report (the process did not finish cleanly)"},
                        {"final_position", nullptr},
                        {"distance_to_source", nullptr}};
    if (i == 0) a.update({{"mode", "individual"}, {"steps", 0}, {"final_position", {1.0, 2.0, 0.0}}});
    agents.push_back(a);
  }
  return {{"scenario", "bowl"},
          {"seed", 1},
          {"steps", 0},
          {"converged", false},
          {"reason", "interrupted"},
          {"final_distance", nullptr},
          {"wall_time_s", 2.5},
          {"agents", agents},
          {"messages", {{"sent", 0}, {"received", 0}, {"dropped", 0}}},
          {"startup", {{"all_agents_ready_s", nullptr}}},
          {"groups", nlohmann::json::array()},
          {"switches", nlohmann::json::array()},
          {"faults", nlohmann::json::array()},
          {"invariant_violations", 0},
          {"violations", nlohmann::json::array()},
          {"process_failures", nlohmann::json::array()},
          {"run_dir", "runs/x"}};
}
std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

TEST(Summary, AnInterruptedStartOfFiveHundredAgentsIsAFewLinesNotFiveHundredRows) {
  const std::string text = format_summary(interrupted_summary(3, 500));
  EXPECT_NE(text.find("497 agents never started (ids 3-499)"), std::string::npos) << text;
  EXPECT_NE(text.find("2 agents started but sent no pose and wrote no report (ids 1-2)"), std::string::npos) << text;
  EXPECT_EQ(text.find("unknown"), std::string::npos) << text;
  EXPECT_LT(lines(text), 20u) << text;
  EXPECT_NE(text.find("(1.000, 2.000, 0.000)"), std::string::npos) << "an agent with a position keeps its row";
}
