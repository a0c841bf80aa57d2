// `swarm bench --scaling --quick --json` as CI runs it: every size gets a row with every figure,
// raw DDS is beside the unpacked sizes, and the table and the picture are written. No timing
// assertions: a size that is not all ready is a result, not a failure.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "bench_process.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

using swarm::bench::test::processes_mentioning;
using swarm::bench::test::run;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Width and height of a PNG's IHDR chunk, or {0, 0} when the bytes are no PNG.
std::pair<unsigned, unsigned> png_size(const std::string& b) {
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
  const auto be32 = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

TEST(SwarmBenchScaling, QuickGivesEveryFigureForEverySizeWithRawDdsBesideItACsvAndAPicture) {
  const fs::path out = fs::temp_directory_path() / ("swarm-test-scaling-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto [rc, stdout_text] = run("'" SWARM_BIN_DIR "/swarm' bench --scaling --quick --json --out '" + out.string() +
                                     "' 2>'" + out.string() + ".err'");
  ASSERT_EQ(rc, 0) << "swarm bench --scaling --quick --json failed; see " << out << ".err";
  const json r = json::parse(stdout_text, nullptr, false);
  ASSERT_FALSE(r.is_discarded()) << "stdout is not one JSON object:\n" << stdout_text;
  ASSERT_TRUE(r.contains("scaling")) << r.dump(1);
  EXPECT_FALSE(r.contains("roundtrip_us")) << "--scaling alone runs only the curve";
  const json& rows = r["scaling"]["rows"];
  ASSERT_TRUE(rows.is_array());

  std::map<std::string, std::set<int>> sides;  // side -> agent counts
  for (const auto& row : rows) {
    SCOPED_TRACE(row.dump());
    for (const char* k : {"side", "agents", "processes", "agents_per_process", "all_ready", "ready_s", "agents_ready",
                          "not_ready_by_s", "cpu_s", "udp_datagrams", "rss_mb", "wall_s"})
      EXPECT_TRUE(row.contains(k)) << "no " << k;
    EXPECT_FALSE(row.contains("error"));
    ASSERT_TRUE(row["agents"].is_number_integer());
    sides[row["side"].get<std::string>()].insert(row["agents"].get<int>());
    // Ready, or not all ready with how many were and by when.
    if (row["all_ready"].get<bool>()) {
      EXPECT_TRUE(row["ready_s"].is_number());
      EXPECT_EQ(row["agents_ready"], row["agents"]);
    } else {
      EXPECT_TRUE(row["ready_s"].is_null());
      EXPECT_TRUE(row["agents_ready"].is_number());
      EXPECT_TRUE(row["not_ready_by_s"].is_number());
    }
    EXPECT_GE(row["cpu_s"].get<double>(), 0.0);
    EXPECT_GT(row["udp_datagrams"].get<double>(), 0.0) << "DDS discovery sends datagrams";
    EXPECT_GT(row["rss_mb"].get<double>(), 0.0);
  }
  EXPECT_EQ(sides["swarm"], (std::set<int>{4, 8}));
  EXPECT_EQ(sides["raw-dds"], (std::set<int>{4, 8})) << "raw DDS beside every unpacked size";
  EXPECT_EQ(sides["swarm-packed"], (std::set<int>{32}));

  const std::string csv = slurp(out / "scaling.csv");
  EXPECT_EQ(r["scaling"]["csv"], (out / "scaling.csv").string());
  EXPECT_EQ(csv.rfind("side,agents,", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(rows.size()) + 1) << csv;
  const std::string png = slurp(out / "scaling.png");
  EXPECT_EQ(r["scaling"]["png"], (out / "scaling.png").string());
  const auto [w, h] = png_size(png);
  EXPECT_GE(w, 600u) << "scaling.png is not a PNG of a readable size";
  EXPECT_GE(h, 400u);
  EXPECT_GT(png.size(), 20000u) << "scaling.png is too small to hold four plots";

  EXPECT_EQ(processes_mentioning(out.string()), 0) << "a process of the bench is still running";
  fs::remove_all(out);
  fs::remove(out.string() + ".err");
}

TEST(SwarmBenchScaling, ABadSizeIsRefusedNamingTheFlagBeforeAnythingRuns) {
  const auto [rc, text] = run("'" SWARM_BIN_DIR "/swarm' bench --scaling --scaling-packed 100,5000x4 2>&1");
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find("--scaling-packed"), std::string::npos) << text;
  EXPECT_NE(text.find("5000x4"), std::string::npos) << text;
  const auto [rc2, text2] = run("'" SWARM_BIN_DIR "/swarm' bench --scaling-sizes 8 2>&1");
  EXPECT_NE(rc2, 0) << text2;
  EXPECT_NE(text2.find("--scaling"), std::string::npos) << text2;
}

}  // namespace
