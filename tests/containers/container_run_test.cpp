// One container per process under podman, for real (label container: root, podman, podman-compose,
// debootstrap; deploy/install-deps.sh installs them). The image is built from this build
// (deploy/podman/build-image.sh; the debootstrap base is reused when present), `swarm compose`
// writes the file, deploy/podman/run.sh runs it. A lock-step thesis run as containers converges
// with no invariant violation and a complete recording, gives exactly the trajectories of the
// process run of the same seed, and leaves the host as it was: no container, network or image of
// the run, net.ipv4.ip_forward and the nft ruleset unchanged. Nothing here skips: a machine
// without podman fails, naming what is missing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "podman_host.hpp"

using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;
using swarm::isolation::run_command;

namespace {

// The image of this build, for every test of this program (podman_host.hpp).
[[maybe_unused]] const ::testing::Environment* const kImage = ::testing::AddGlobalTestEnvironment(new PodmanImage);

class ContainerRun : public ::testing::Test {
 protected:
  void SetUp() override { before_ = Host::take(); }
  // What a failed or timed-out run (run.sh killed before its own clean-up) would leave: the
  // project's containers, its network, ip_forward. Nothing when run.sh cleaned up.
  void TearDown() override {
    if (project_.empty()) return;
    for (const auto& c : lines_of("podman", {"ps", "-a", "--format", "{{.Names}}", "--filter",
                                             "label=io.podman.compose.project=" + project_}))
      run_command("podman", {"rm", "-f", c});
    run_command("podman", {"network", "rm", "-f", project_});
    run_command("sysctl",
                {"-q", "-w", "net.ipv4.ip_forward=" + before_.ip_forward.substr(0, before_.ip_forward.find('\n'))});
  }
  std::string project_;
  Host before_;
};

}  // namespace

TEST_F(ContainerRun, AComposeFileUnderPodmanComposeConvergesWithTheProcessRunsTrajectoriesAndLeavesTheHostAsItWas) {
  const std::string dir = fresh_dir("containers");
  std::filesystem::create_directories(dir);
  const std::string tag = "swarm-test-" + std::to_string(::getpid());
  project_ = tag;

  const std::string image = PodmanImage::tag();

  // The compose file, one container per process.
  Child compose = Child::start({bin("swarm"), "compose", "thesis-6.3.3-p0.90", "-o", dir + "/compose.yaml", "--image",
                                image, "--project", tag, "--json"},
                               dir + "/compose.json");
  ASSERT_EQ(compose.wait(60s), 0) << compose.output();
  const json c = json::parse(compose.output(), nullptr, false);
  ASSERT_FALSE(c.is_discarded()) << compose.output();
  ASSERT_EQ(c["services"].size(), 7u) << "5 agents, the field service and the recorder";

  Child run =
      Child::start({kPodmanDir + "/run.sh", dir + "/compose.yaml", "--timeout", "300", "--json"}, dir + "/run.json");
  const int rc = run.wait(420s);
  const json r = last_json_line(run.output());
  ASSERT_FALSE(r.is_discarded()) << run.output() << "\n(podman-compose's output: " << dir << "/podman-compose.log)";
  EXPECT_EQ(rc, 0) << r.dump(2);
  ASSERT_EQ(r["containers"].get<int>(), 7);
  for (const auto& [name, code] : r["exit_codes"].items())
    EXPECT_EQ(code, "0") << name << " (see " << dir << "/run/" << name << ".log)";
  std::printf(
      "[ measure ] 5 agent containers + field service + recorder: up %.1f s, mission over %.1f s after up, torn down in %.1f s\n",
      r["up_s"].get<double>(), r["mission_s"].get<double>(), r["down_s"].get<double>());

  // The mission, its recording and its invariants, from the run folder on the bind mount.
  const std::string run_dir = dir + "/run";
  const json field = read_json(run_dir + "/field_service.report.json");
  EXPECT_EQ(field["reason"], "converged") << field.dump(2);
  const json recorder = read_json(run_dir + "/recorder.report.json");
  EXPECT_TRUE(recorder["completeness"]["recorded_everything"].get<bool>()) << recorder["completeness"].dump(2);
  Child check = Child::start({bin("swarm"), "check", run_dir, "--json"}, dir + "/check.json");
  EXPECT_EQ(check.wait(60s), 0) << check.output();
  const json v = json::parse(check.output(), nullptr, false);
  ASSERT_FALSE(v.is_discarded()) << check.output();
  EXPECT_EQ(v["violations"].get<int>(), 0) << v.dump(2);
  // Each agent really ran in its container: pid 1, the config of its eth0.
  for (int i = 0; i < 5; ++i) {
    std::ifstream log(run_dir + "/agent-" + std::to_string(i) + ".log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("swarm-agent pid 1 "), std::string::npos) << "agent " << i;
    EXPECT_NE(text.find("<NetworkInterface name=\"eth0\" multicast=\"true\""), std::string::npos) << "agent " << i;
  }

  // The process run of the same seed: lock-step gives the same trajectories, step by step.
  Child proc = Child::start({bin("swarm"), "run", "thesis-6.3.3-p0.90", "--json", "--quiet", "--out", dir + "/process"},
                            dir + "/process.json");
  ASSERT_EQ(proc.wait(180s), 0) << proc.output();
  const json p = json::parse(proc.output(), nullptr, false);
  ASSERT_FALSE(p.is_discarded()) << proc.output();
  EXPECT_EQ(p["steps"].get<std::uint64_t>(), field["steps"].get<std::uint64_t>());
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(trajectory(run_dir, i), trajectory(dir + "/process", i))
        << "agent " << i << ": the containers' trajectory differs";

  // Nothing of the run is left.
  expect_host_as_before(before_);
  EXPECT_TRUE(processes_mentioning(dir).empty());
}
