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

#include <cstdlib>
#include <fstream>
#include <set>

#include "../integration/swarm_process.hpp"
#include "swarm/isolation/command.hpp"

using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;
using swarm::isolation::run_command;

namespace {

const std::string kPodmanDir = std::string(SWARM_SOURCE_DIR) + "/deploy/podman";

// Lines of a command's output, sorted (podman's listings).
std::set<std::string> lines_of(const std::string& tool, const std::vector<std::string>& args) {
  std::set<std::string> out;
  std::istringstream in(run_command(tool, args).output);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.insert(line);
  return out;
}

// What a run may change on the host and must put back.
struct Host {
  std::string ip_forward;
  std::string ruleset;
  std::set<std::string> containers, networks, images;
  static Host take() {
    Host h;
    h.ip_forward = run_command("sysctl", {"-n", "net.ipv4.ip_forward"}).output;
    h.ruleset = run_command("nft", {"list", "ruleset"}).output;
    h.containers = lines_of("podman", {"ps", "-a", "--format", "{{.Names}}"});
    h.networks = lines_of("podman", {"network", "ls", "--format", "{{.Name}}"});
    // The debootstrap base is the image cache, kept on purpose (build-image.sh); every other
    // image counts.
    for (const auto& i : lines_of("podman", {"images", "-a", "--format", "{{.Repository}}:{{.Tag}} {{.ID}}"}))
      if (i.rfind("localhost/swarm-base:", 0) != 0) h.images.insert(i);
    return h;
  }
};

// The last line of a script's stdout as JSON (its --json object), or a discarded value.
json last_json_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return json::parse(last, nullptr, false);
}

std::vector<std::vector<double>> trajectory(const std::string& run_dir, int agent) {
  const json rep = read_json(run_dir + "/agent-" + std::to_string(agent) + ".report.json");
  std::vector<std::vector<double>> t;
  for (const auto& p : rep["trajectory"]) t.push_back(p.get<std::vector<double>>());
  return t;
}

class ContainerRun : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::geteuid(), 0u) << "the container tests run podman as root (sudo ctest -L container)";
    for (const char* tool : {"podman", "podman-compose", "debootstrap", "nft", "sysctl"})
      ASSERT_FALSE(swarm::isolation::find_tool(tool).empty()) << tool << " is not installed: bash deploy/install-deps.sh";
    // Every podman command of the test reads the shipped settings, as the scripts do.
    ::setenv("CONTAINERS_CONF", (kPodmanDir + "/containers.conf").c_str(), 1);
    before_ = Host::take();
  }
  // What a failed or timed-out run (run.sh killed before its own clean-up) would leave: the
  // project's containers, its network, the image, ip_forward. Nothing when run.sh cleaned up.
  void TearDown() override {
    if (project_.empty()) return;
    for (const auto& c : lines_of("podman", {"ps", "-a", "--format", "{{.Names}}", "--filter", "label=io.podman.compose.project=" + project_}))
      run_command("podman", {"rm", "-f", c});
    run_command("podman", {"network", "rm", "-f", project_});
    if (!image_.empty()) run_command("podman", {"rmi", "-f", image_});
    run_command("sysctl", {"-q", "-w", "net.ipv4.ip_forward=" + before_.ip_forward.substr(0, before_.ip_forward.find('\n'))});
  }
  std::string project_, image_;
  Host before_;
};

}  // namespace

TEST_F(ContainerRun, ALockStepThesisRunAsContainersConvergesWithTheProcessRunsTrajectoriesAndLeavesTheHostAsItWas) {
  const std::string dir = fresh_dir("containers");
  std::filesystem::create_directories(dir);
  const std::string tag = "swarm-test-" + std::to_string(::getpid());
  project_ = tag;

  // The image of this build.
  image_ = "localhost/" + tag + ":latest";
  Child build = Child::start({kPodmanDir + "/build-image.sh", "--bin-dir", SWARM_BIN_DIR, "--tag", image_, "--json"},
                             dir + "/build.json");
  ASSERT_EQ(build.wait(900s), 0) << build.output();
  const json b = last_json_line(build.output());
  ASSERT_FALSE(b.is_discarded()) << build.output();
  std::printf("[ measure ] build-image.sh: base %s (%.1f s), image %.1f s, %.0f MB (base %.0f MB)\n",
              b["base_reused"].get<bool>() ? "reused" : "built", b["base_build_s"].get<double>(),
              b["image_build_s"].get<double>(), b["image_bytes"].get<double>() / 1e6, b["base_bytes"].get<double>() / 1e6);

  // The compose file, one container per process.
  Child compose = Child::start({bin("swarm"), "compose", "thesis-6.3.3-p0.90", "-o", dir + "/compose.yaml", "--image", image_,
                                "--project", tag, "--json"},
                               dir + "/compose.json");
  ASSERT_EQ(compose.wait(60s), 0) << compose.output();
  const json c = json::parse(compose.output(), nullptr, false);
  ASSERT_FALSE(c.is_discarded()) << compose.output();
  ASSERT_EQ(c["services"].size(), 7u) << "5 agents, the field service and the recorder";

  Child run = Child::start({kPodmanDir + "/run.sh", dir + "/compose.yaml", "--timeout", "300", "--json"}, dir + "/run.json");
  const int rc = run.wait(420s);
  const json r = last_json_line(run.output());
  ASSERT_FALSE(r.is_discarded()) << run.output() << "\n(podman-compose's output: " << dir << "/podman-compose.log)";
  EXPECT_EQ(rc, 0) << r.dump(2);
  ASSERT_EQ(r["containers"].get<int>(), 7);
  for (const auto& [name, code] : r["exit_codes"].items()) EXPECT_EQ(code, "0") << name << " (see " << dir << "/run/" << name << ".log)";
  std::printf("[ measure ] 5 agent containers + field service + recorder: up %.1f s, mission over %.1f s after up, torn down in %.1f s\n",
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
    EXPECT_NE(text.find("<NetworkInterface name=\"eth0\" multicast=\"true\" />"), std::string::npos) << "agent " << i;
  }

  // The process run of the same seed: lock-step gives the same trajectories, step by step.
  Child proc = Child::start({bin("swarm"), "run", "thesis-6.3.3-p0.90", "--json", "--quiet", "--out", dir + "/process"},
                            dir + "/process.json");
  ASSERT_EQ(proc.wait(180s), 0) << proc.output();
  const json p = json::parse(proc.output(), nullptr, false);
  ASSERT_FALSE(p.is_discarded()) << proc.output();
  EXPECT_EQ(p["steps"].get<std::uint64_t>(), field["steps"].get<std::uint64_t>());
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(trajectory(run_dir, i), trajectory(dir + "/process", i)) << "agent " << i << ": the containers' trajectory differs";

  // Nothing of the run is left.
  ASSERT_EQ(run_command("podman", {"rmi", image_}).code, 0);
  image_.clear();
  const Host after = Host::take();
  EXPECT_EQ(after.containers, before_.containers) << "containers left";
  EXPECT_EQ(after.networks, before_.networks) << "networks left";
  EXPECT_EQ(after.images, before_.images) << "images left";
  EXPECT_EQ(after.ip_forward, before_.ip_forward) << "net.ipv4.ip_forward not put back";
  EXPECT_EQ(after.ruleset, before_.ruleset) << "the host's nft ruleset changed";
  EXPECT_TRUE(processes_mentioning(dir).empty());
}
