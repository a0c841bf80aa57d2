// Lost data is never a success: a run folder that cannot hold the run is refused before anything
// starts (exit 2), a recorder killed mid-run or stopped by a full disk makes the run exit 1 and
// say what was lost (docs/RECORDING.md, "The run's verdict").
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>

#include "swarm_process.hpp"

using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// A tmpfs of `size` mounted at a fresh folder, unmounted (and removed) however the test ends.
struct Tmpfs {
  std::string dir;
  bool mounted = false;
  std::string error;
  Tmpfs(const std::string& name, const std::string& size) : dir(fresh_dir(name)) {
    std::filesystem::create_directories(dir);
    if (::geteuid() != 0) {
      error = "needs root to mount a tmpfs";
      return;
    }
    mounted = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
    if (!mounted) error = std::string("mount tmpfs: ") + std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

// Writes zeros into `path` until the filesystem is full.
void fill(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return;
  static const std::vector<char> block(64 * 1024, 0);
  while (std::fwrite(block.data(), 1, block.size(), f) == block.size() && std::fflush(f) == 0) {}
  std::fclose(f);
}

// Waits until RUN/recorder.ready names the recorder's pid (0 on timeout).
pid_t recorder_pid(const std::string& run, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream f(run + "/recorder.ready");
    pid_t pid = 0;
    if (f >> pid && pid > 0) return pid;
    std::this_thread::sleep_for(10ms);
  }
  return 0;
}

std::string short_run(const std::string& dir) {
  return write_scenario(dir, "short",
                        "name: short\nseed: 3\nfield: {kind: bowl, center: [10, 10]}\nnoise: {kind: none}\n"
                        "agents: {count: 3, region: {min: [0, 0], max: [2, 2]}}\n"
                        "strategy: {type: gradient, step: 0.05}\nstop: {max_steps: 60}\n");
}

}  // namespace

TEST(LostData, ARunFolderWithoutRoomForTheRunIsRefusedBeforeAnythingStarts) {
  Tmpfs disk("lost-tiny-disk", "200k");
  if (!disk.mounted) GTEST_SKIP() << disk.error;
  const std::string run = disk.dir + "/run";
  Child c = Child::start({bin("swarm"), "run", "bowl", "--json", "--quiet", "--out", run}, disk.dir + ".stdout");
  EXPECT_EQ(c.wait(30s), 2);
  const json j = json::parse(c.output(), nullptr, false);
  ASSERT_TRUE(j.is_object()) << "not one JSON object on stdout: " << c.output();
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_EQ(j["error"]["key"], "--out");
  EXPECT_NE(j["error"]["reason"].get<std::string>().find("the run needs about"), std::string::npos) << j.dump(2);
  EXPECT_FALSE(std::filesystem::exists(run + "/run.db")) << "nothing was started";
  EXPECT_TRUE(processes_mentioning(run).empty());
  std::remove((disk.dir + ".stdout").c_str());
}

TEST(LostData, AKilledRecorderMakesTheRunExitOneSayingWhatWasLost) {
  const std::string dir = fresh_dir("lost-recorder");
  const std::string run = dir + "/run";
  Child c = Child::start({bin("swarm"), "run", short_run(dir), "--json", "--quiet", "--out", run}, dir + "/out.json");
  const pid_t rec = recorder_pid(run, 30s);
  ASSERT_GT(rec, 0) << "the recorder never became ready";
  ASSERT_EQ(::kill(rec, SIGKILL), 0);
  EXPECT_EQ(c.wait(90s), 1);
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_TRUE(s.is_object()) << c.output();
  ASSERT_FALSE(s["recording"]["lost"].empty()) << s["recording"].dump(2);
  EXPECT_NE(s["recording"]["lost"][0].get<std::string>().find("killed by signal 9"), std::string::npos)
      << s["recording"].dump(2);
  EXPECT_FALSE(s["recording"]["complete"].get<bool>());
  EXPECT_TRUE(processes_mentioning(run).empty());
  std::filesystem::remove_all(dir);
}

TEST(LostData, ADiskThatFillsMidRunMakesTheRunExitOne) {
  // Room for the preflight's estimate (3 agents x 60 steps), then filled once the recorder runs.
  Tmpfs disk("lost-full-disk", "16m");
  if (!disk.mounted) GTEST_SKIP() << disk.error;
  const std::string run = disk.dir + "/run";
  const std::string scenario = short_run(fresh_dir("lost-full-disk-scenario"));
  Child c = Child::start({bin("swarm"), "run", scenario, "--json", "--quiet", "--out", run}, disk.dir + ".stdout");
  ASSERT_GT(recorder_pid(run, 30s), 0) << "the recorder never became ready";
  fill(disk.dir + "/filler");
  const int rc = c.wait(90s);
  EXPECT_EQ(rc, 1);
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_TRUE(s.is_object()) << c.output();
  EXPECT_FALSE(s["recording"]["complete"].get<bool>()) << s["recording"].dump(2);
  EXPECT_FALSE(s["recording"]["lost"].empty()) << s["recording"].dump(2);
  EXPECT_TRUE(processes_mentioning(run).empty());
  std::remove(c.out_path.c_str());
  std::filesystem::remove_all(std::filesystem::path(scenario).parent_path());
}
