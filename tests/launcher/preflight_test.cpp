// The run folder's preflight: refused before anything starts when it cannot hold the run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>

#include "swarm/launcher/preflight.hpp"
#include "swarm/scenario/scenario.hpp"

namespace fs = std::filesystem;
using namespace swarm;

namespace {
struct TempDir {
  fs::path path =
      fs::temp_directory_path() / ("swarm-preflight-test-" + std::to_string(::getpid()) + "-" +
                                   std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  ~TempDir() { fs::remove_all(path); }
};
launcher::FreeSpace free_bytes(std::uint64_t n) {
  return [n](const std::string&) { return std::optional<std::uint64_t>(n); };
}
}  // namespace

TEST(Preflight, TheEstimateIsAgentsTimesStepsTimesBytesPerSamplePlusTheFixedPart) {
  EXPECT_EQ(launcher::estimated_run_bytes(3, 500), launcher::kFixedRunBytes + 3 * 500 * launcher::kBytesPerAgentStep);
  EXPECT_EQ(launcher::estimated_run_bytes(247, std::numeric_limits<std::uint64_t>::max()),
            std::numeric_limits<std::uint64_t>::max());  // saturates, never wraps to a small number
}

TEST(Preflight, AFolderWithRoomIsCreatedAndLeftEmpty) {
  TempDir t;
  const fs::path run = t.path / "a" / "run";
  launcher::prepare_out_dir(run.string(), 1000, free_bytes(2000));
  EXPECT_TRUE(fs::is_directory(run));
  EXPECT_TRUE(fs::is_empty(run));  // the write probe is gone
}

TEST(Preflight, AFolderWithoutRoomForTheEstimateIsRefusedNamingBothSizes) {
  TempDir t;
  try {
    launcher::prepare_out_dir(t.path.string(), launcher::estimated_run_bytes(3, 500), free_bytes(200 * 1024));
    FAIL() << "accepted 200 KiB for a run of 13.5 MiB";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.key(), "--out");
    EXPECT_NE(e.message().find("has 0.2 MiB free, the run needs about 13.5 MiB"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(t.path)) << "a refused run leaves no folder it made";
}

TEST(Preflight, AFolderThatCannotBeCreatedIsRefused) {
  TempDir t;
  fs::create_directories(t.path);
  std::ofstream(t.path / "file") << "x";
  try {
    launcher::prepare_out_dir((t.path / "file" / "run").string(), 0, free_bytes(1 << 30));
    FAIL() << "accepted a folder under a file";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.key(), "--out");
    EXPECT_NE(e.message().find("cannot be created"), std::string::npos) << e.what();
  }
}

TEST(Preflight, AFailingStatvfsIsRefusedRatherThanGuessed) {
  TempDir t;
  EXPECT_THROW(
      launcher::prepare_out_dir(t.path.string(), 0, [](const std::string&) { return std::optional<std::uint64_t>(); }),
      scenario::ScenarioError);
}

TEST(Preflight, StatvfsReportsTheTemporaryFoldersFreeSpace) {
  const auto n = launcher::statvfs_free_bytes(fs::temp_directory_path().string());
  ASSERT_TRUE(n.has_value());
  EXPECT_GT(*n, 0u);
  EXPECT_FALSE(launcher::statvfs_free_bytes("/nonexistent/swarm").has_value());
}
