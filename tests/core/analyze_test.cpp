// `swarm analyze` through CLI11 exactly as the `swarm` main wires it: parse argv, check the JSON.
#include <gtest/gtest.h>

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swarm/analyze/analyze.hpp"

namespace {

struct Run {
  int code = -1;
  std::string out, err;
};

Run run(std::vector<std::string> args) {
  CLI::App app("swarm");
  int code = -1;
  swarm::analyze::register_commands(app, code);
  std::vector<const char*> argv{"swarm"};
  for (auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  auto* old_out = std::cout.rdbuf(out.rdbuf());
  auto* old_err = std::cerr.rdbuf(err.rdbuf());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    code = app.exit(e);
  }
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  return {code, out.str(), err.str()};
}

}  // namespace

TEST(AnalyzeCli, NminThesisVariantGivesThreeAndFourOnSection633) {
  // delta = the field change recovered from the printed bound 2.8429 (see nmin_test.cpp).
  auto r = run({"analyze", "nmin", "--sigma", "341.0085", "--delta", "620.4486", "--p", "0.9", "--epsilon", "50", "--m",
                "1.5", "--variant", "thesis", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["n_min"], 3);
  EXPECT_NEAR(j["bound"].get<double>(), 2.8429, 1e-3);
  EXPECT_EQ(j["clamped"], false);
  EXPECT_EQ(j["variant"], "thesis");
  auto r2 = run({"analyze", "nmin", "--sigma", "341.0085", "--delta", "620.4486", "--p", "0.91", "--epsilon", "50",
                 "--m", "1.5", "--variant", "thesis", "--json"});
  EXPECT_EQ(nlohmann::json::parse(r2.out)["n_min"], 4);
  auto r3 = run({"analyze", "nmin", "--sigma", "341.0085", "--delta", "620.4486", "--p", "0.9", "--epsilon", "50",
                 "--m", "1.5", "--json"});
  const auto j3 = nlohmann::json::parse(r3.out);
  EXPECT_EQ(j3["variant"], "exact");
  EXPECT_EQ(j3["n_min"], 3);
  EXPECT_EQ(j3["clamped"], true);
}

TEST(AnalyzeCli, ExplorabilityPrintsTheFourProbabilities) {
  auto r =
      run({"analyze", "explorability", "--sigma", "1", "--epsilon", "0.5", "--step", "1", "--gradient", "3", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"p_sup_seeking", "p_sup_strolling", "false_walk_seeking", "false_walk_strolling"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["false_walk_seeking"].get<double>(), 0.5 * (1 - j["p_sup_seeking"].get<double>()), 1e-12);
  auto text = run({"analyze", "explorability", "--sigma", "1", "--epsilon", "0.5", "--step", "1", "--gradient", "3"});
  EXPECT_NE(text.out.find("Prop. 3.2.5"), std::string::npos);
}

TEST(AnalyzeCli, HinfAndKalmanReportClosedFormsAndNumerics) {
  auto h = run({"analyze", "hinf", "--agents", "3", "--radius", "0.2", "--q", "1", "--w", "0.01", "--v", "0.01",
                "--gamma", "3", "--json"});
  ASSERT_EQ(h.code, 0) << h.err;
  const auto jh = nlohmann::json::parse(h.out);
  EXPECT_TRUE(jh["feasible"].get<bool>());
  EXPECT_NEAR(jh["gamma_exact"].get<double>(), jh["gamma_sufficient"].get<double>(),
              1e-4 * jh["gamma_sufficient"].get<double>());
  EXPECT_EQ(jh["p_steady"].size(), 3u);
  auto k =
      run({"analyze", "kalman", "--agents", "5", "--radius", "0.5", "--sigma-v", "0.1", "--sigma-w", "0.3", "--json"});
  ASSERT_EQ(k.code, 0) << k.err;
  const auto jk = nlohmann::json::parse(k.out);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(jk["posterior_variance"]["closed_form"][i].get<double>(),
                jk["posterior_variance"]["numerical"][i].get<double>(), 1e-9);
}

TEST(AnalyzeCli, BadArgumentsNameTheFlagAndExitWithTwo) {
  auto r = run({"analyze", "nmin", "--sigma", "1", "--delta", "3", "--p", "1.5", "--epsilon", "0.5", "--m", "1.5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--p"), std::string::npos);
  EXPECT_TRUE(r.out.empty());
  auto s = run({"analyze", "explorability", "--sigma", "-1", "--epsilon", "0.5", "--step", "1", "--gradient", "3"});
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("--sigma"), std::string::npos);
  auto n = run({"analyze", "kalman", "--agents", "0", "--radius", "0.5", "--sigma-v", "0.1", "--sigma-w", "0.3"});
  EXPECT_EQ(n.code, 2);
  EXPECT_NE(n.err.find("--agents"), std::string::npos);
  auto m = run({"analyze", "hinf", "--agents", "3", "--radius", "0.5", "--q", "1", "--w", "0.1"});
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("--v"), std::string::npos);
}
