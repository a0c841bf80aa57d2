// The pure parts of `swarm bench --scaling`: the size lists of its flags, its table, its ETA.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "swarm/bench/scaling.hpp"

namespace {
using swarm::bench::parse_scaling_sizes;
using swarm::bench::ScalingSize;

// The message of the std::invalid_argument that parse_scaling_sizes throws, or "" when it does not.
std::string refusal(const std::string& flag, const std::string& text, bool packed) {
  try {
    parse_scaling_sizes(flag, text, packed);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ScalingSizes, ProcessCountsAreReadInTheirOrderWithoutRepeats) {
  const auto s = parse_scaling_sizes("--scaling-sizes", "8,16,8,200", false);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], (ScalingSize{8, 1}));
  EXPECT_EQ(s[1], (ScalingSize{16, 1}));
  EXPECT_EQ(s[2], (ScalingSize{200, 1}));
}

TEST(ScalingSizes, PackedSizesTakeSixteenPerProcessUnlessTheyNameTheirOwn) {
  const auto s = parse_scaling_sizes("--scaling-packed", "100,1000x40,8", true);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], (ScalingSize{100, 16}));
  EXPECT_EQ(s[0].processes(), 7);
  EXPECT_EQ(s[1], (ScalingSize{1000, 40}));
  EXPECT_EQ(s[2], (ScalingSize{8, 8}));  // fewer agents than 16: one process of all of them
}

TEST(ScalingSizes, NoneIsTheEmptyList) { EXPECT_TRUE(parse_scaling_sizes("--scaling-packed", "none", true).empty()); }

TEST(ScalingSizes, ABadEntryIsRefusedNamingTheFlagAndTheEntry) {
  EXPECT_EQ(refusal("--scaling-sizes", "8,x,16", false), "--scaling-sizes: 'x' is not a process count from 2 to 247");
  EXPECT_EQ(refusal("--scaling-sizes", "8,300", false), "--scaling-sizes: '300' is not a process count from 2 to 247");
  EXPECT_EQ(refusal("--scaling-sizes", "1", false), "--scaling-sizes: '1' is not a process count from 2 to 247");
  EXPECT_NE(refusal("--scaling-sizes", "8,", false).find("ends with a comma"), std::string::npos);
  EXPECT_NE(refusal("--scaling-sizes", "", false).find("empty list"), std::string::npos);
  EXPECT_EQ(refusal("--scaling-sizes", "100x16", false),
            "--scaling-sizes: '100x16' is not a process count from 2 to 247");
  EXPECT_EQ(refusal("--scaling-packed", "100x0", true),
            "--scaling-packed: '100x0' is not NxK with a pack size K from 2 to 100");
  EXPECT_EQ(refusal("--scaling-packed", "5000x4", true).rfind("--scaling-packed: '5000x4' needs 1250 processes", 0),
            0u);
}

TEST(ScalingSizes, TheDefaultsAreTheIssuesAndQuickIsTiny) {
  using swarm::bench::default_scaling_sizes;
  EXPECT_EQ(default_scaling_sizes(false, false).size(), 6u);
  EXPECT_EQ(default_scaling_sizes(false, false).back(), (ScalingSize{200, 1}));
  EXPECT_EQ(default_scaling_sizes(false, true).back(), (ScalingSize{1000, 16}));
  for (const auto& s : default_scaling_sizes(true, false)) EXPECT_LE(s.agents, 8);
  for (const auto& s : default_scaling_sizes(true, true)) EXPECT_LE(s.agents, 32);
}

TEST(ScalingTable, TheCsvHasAHeaderAndOneLinePerRowWithEmptyCellsForNulls) {
  const nlohmann::json rows = {{{"side", "swarm"}, {"agents", 8}, {"all_ready", true}, {"ready_s", 0.5}},
                               {{"side", "raw-dds"}, {"agents", 200}, {"all_ready", false}, {"ready_s", nullptr}}};
  const std::string csv = swarm::bench::scaling_csv(rows);
  const auto& cols = swarm::bench::scaling_columns();
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), static_cast<long>(cols.size()) - 1);
  EXPECT_EQ(header.rfind("side,agents,processes,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("\nswarm,8,,"), std::string::npos);
  EXPECT_NE(csv.find("true,0.5,"), std::string::npos);
  EXPECT_NE(csv.find("\nraw-dds,200,,,false,,"), std::string::npos);
}

TEST(ScalingEta, TheGuessesLeftAreScaledByHowTheRunsSoFarCompared) {
  using swarm::bench::scaling_eta_s;
  EXPECT_DOUBLE_EQ(scaling_eta_s(0.0, 0.0, 100.0), 100.0);  // nothing done yet: the guess
  EXPECT_DOUBLE_EQ(scaling_eta_s(10.0, 20.0, 100.0), 200.0);
  EXPECT_DOUBLE_EQ(scaling_eta_s(10.0, 5.0, 100.0), 50.0);
  // A size's guess grows with its processes and stops near its timeout (a swarm run steps on
  // after it without the missing agents).
  using swarm::bench::scaling_guess_s;
  EXPECT_LT(scaling_guess_s({16, 1}, false, 170.0), scaling_guess_s({128, 1}, false, 170.0));
  EXPECT_LE(scaling_guess_s({200, 1}, true, 60.0), 75.0);
  EXPECT_LE(scaling_guess_s({200, 1}, false, 60.0), 180.0);
}

}  // namespace
