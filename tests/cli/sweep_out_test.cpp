// `swarm sweep --out DIR`: the per-episode table as CSV and JSON equal to what --json --episodes
// prints, valid PNG histograms, and an --out that cannot be made refused before any episode runs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/sweep/table.hpp"
#include "swarm_cli.hpp"

namespace fs = std::filesystem;

using namespace swarm::testing;

namespace {

// One CSV line split at its commas (the table quotes only its last field, the error).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

std::string first_or_empty(const nlohmann::json& steps) {
  return steps.empty() ? std::string() : std::to_string(steps.front().get<std::uint64_t>());
}

TEST(SweepOut, WritesTheEpisodeTableAsCsvAndJsonEqualToTheEpisodesPrintedAndValidPngs) {
  const fs::path dir = scratch("ok") / "made" / "here";  // --out makes missing folders
  const Result r = run_swarm(
      {"sweep", "thesis-6.3.1-r10", "--seeds", "5", "--quiet", "--json", "--episodes", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json printed = nlohmann::json::parse(r.out);
  ASSERT_EQ(printed["list"].size(), 5u);

  // sweep.json is what --json --episodes printed (less the list of files written).
  const nlohmann::json file = nlohmann::json::parse(slurp(dir / "sweep.json"));
  ASSERT_TRUE(printed.contains("files"));
  printed.erase("files");
  EXPECT_EQ(file, printed);

  std::stringstream csv(slurp(dir / "episodes.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "seed,converged,steps,final_distance,first_to_cooperative,first_to_individual,to_cooperative,"
            "to_individual,group_sizes,error");
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(fields(line));
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& e = file["list"][i];
    const auto& row = rows[i];
    ASSERT_EQ(row.size(), 10u) << i;
    EXPECT_EQ(std::stoull(row[0]), e["seed"].get<std::uint64_t>());
    EXPECT_EQ(row[1], e["converged"].get<bool>() ? "true" : "false");
    EXPECT_EQ(std::stoull(row[2]), e["steps"].get<std::uint64_t>());
    EXPECT_DOUBLE_EQ(std::stod(row[3]), e["final_distance"].get<double>());
    EXPECT_EQ(row[4], first_or_empty(e["to_cooperative"]));
    EXPECT_EQ(row[5], first_or_empty(e["to_individual"]));
    EXPECT_EQ(row[9], "\"" + e["error"].get<std::string>() + "\"");
  }

  const std::string png_signature = "\x89PNG\r\n\x1a\n";
  for (const char* name :
       {"steps_to_source", "first_switch_to_cooperative", "first_switch_back", "group_sizes", "final_distance"}) {
    const fs::path png = dir / (std::string(name) + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), 2000u) << png;
    EXPECT_EQ(slurp(png).substr(0, 8), png_signature) << png;
    EXPECT_TRUE(fs::exists(dir / (std::string(name) + ".pdf"))) << name;
  }
  fs::remove_all(dir.parent_path().parent_path());
}

TEST(SweepOut, AMissionSweepWritesItsOwnFiguresTable) {
  const fs::path dir = scratch("mission");
  const Result r = run_swarm(
      {"sweep", "thesis-6.4.5-four", "--seeds", "3", "--quiet", "--json", "--episodes", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json file = nlohmann::json::parse(slurp(dir / "sweep.json"));
  ASSERT_EQ(file["list"].size(), 3u);
  EXPECT_EQ(file["list"], nlohmann::json::parse(r.out)["list"]);
  std::stringstream csv(slurp(dir / "episodes.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "seed,final_distance,estimate_error,final_estimate_error,first_merge_step,merge_steps,error");
  for (std::size_t i = 0; i < 3; ++i) {
    std::string line;
    ASSERT_TRUE(std::getline(csv, line)) << i;
    const auto row = fields(line);
    ASSERT_EQ(row.size(), 7u) << line;
    EXPECT_EQ(std::stoull(row[0]), file["list"][i]["seed"].get<std::uint64_t>());
    EXPECT_DOUBLE_EQ(std::stod(row[1]), file["list"][i]["final_distance"].get<double>());
  }
  for (const char* name : {"final_distance", "estimate_error", "first_merge_step"})
    EXPECT_EQ(slurp(dir / (std::string(name) + ".png")).substr(0, 8), "\x89PNG\r\n\x1a\n") << name;
  fs::remove_all(dir);
}

TEST(SweepOut, AnOutThatCannotBeMadeIsBadInputBeforeAnyEpisodeRuns) {
  const fs::path d = scratch("bad");
  std::ofstream(d / "a-file") << "x";  // a folder cannot be made under a file, not even by root
  const fs::path out = d / "a-file" / "sweep";
  const Result r = run_swarm({"sweep", "thesis-6.3.1-r10", "--seeds", "5", "--out", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("reached the source"), std::string::npos) << r.out;  // no sweep, no summary
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(d);
}

TEST(SweepOut, AFileThatCannotBeWrittenIsAFailureAndNotReportedAsWritten) {
  const fs::path d = scratch("unwritable");
  fs::create_directories(d / "episodes.csv");  // a folder where the table goes: it cannot be written
  const Result r = run_swarm({"sweep", "thesis-6.3.1-r10", "--seeds", "2", "--quiet", "--out", d.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((d / "episodes.csv").string()), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("wrote:"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(SweepTable, CsvQuotesTheErrorAndLeavesNeverSwitchedEmpty) {
  swarm::sweep::EpisodeSummary ran;
  ran.seed = 7, ran.converged = true, ran.steps = 40, ran.final_distance = 0.5;
  ran.to_cooperative = {12, 30}, ran.to_individual = {20}, ran.group_sizes = {3, 2};
  swarm::sweep::EpisodeSummary failed;
  failed.seed = 8, failed.error = "bad \"x\", y";
  const std::string csv = swarm::sweep::episodes_csv({ran, failed});
  std::stringstream s(csv);
  std::string header, a, b, rest;
  std::getline(s, header), std::getline(s, a), std::getline(s, b);
  EXPECT_EQ(a, "7,true,40,0.5,12,20,12 30,20,3 2,\"\"");
  EXPECT_EQ(b, "8,false,0,0,,,,,,\"bad \"\"x\"\", y\"");
  EXPECT_FALSE(std::getline(s, rest));
  EXPECT_EQ(swarm::sweep::episode_json(ran)["to_cooperative"], nlohmann::json({12, 30}));
}

}  // namespace
