#pragma once
// What the container tests share: the host's state that a container run may change and must put
// back, the image of this build (built once for the test program, removed at its end), and small
// readers of the runs' outputs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../integration/swarm_process.hpp"
#include "swarm/isolation/command.hpp"

namespace swarm::testing {

inline const std::string kPodmanDir = std::string(SWARM_SOURCE_DIR) + "/deploy/podman";

// Lines of a command's output, sorted (podman's listings).
inline std::set<std::string> lines_of(const std::string& tool, const std::vector<std::string>& args) {
  std::set<std::string> out;
  std::istringstream in(isolation::run_command(tool, args).output);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.insert(line);
  return out;
}

// What a run may change on the host and must put back (the images: PodmanImage checks them).
struct Host {
  std::string ip_forward;
  std::string ruleset;
  std::set<std::string> containers, networks;
  static Host take() {
    Host h;
    h.ip_forward = isolation::run_command("sysctl", {"-n", "net.ipv4.ip_forward"}).output;
    h.ruleset = isolation::run_command("nft", {"list", "ruleset"}).output;
    h.containers = lines_of("podman", {"ps", "-a", "--format", "{{.Names}}"});
    h.networks = lines_of("podman", {"network", "ls", "--format", "{{.Name}}"});
    return h;
  }
  // Every image but the debootstrap base, which is the image cache, kept on purpose (build-image.sh).
  static std::set<std::string> images() {
    std::set<std::string> out;
    for (const auto& i : lines_of("podman", {"images", "-a", "--format", "{{.Repository}}:{{.Tag}} {{.ID}}"}))
      if (i.rfind("localhost/swarm-base:", 0) != 0) out.insert(i);
    return out;
  }
};

inline void expect_host_as_before(const Host& before) {
  const Host after = Host::take();
  EXPECT_EQ(after.containers, before.containers) << "containers left";
  EXPECT_EQ(after.networks, before.networks) << "networks left";
  EXPECT_EQ(after.ip_forward, before.ip_forward) << "net.ipv4.ip_forward not put back";
  EXPECT_EQ(after.ruleset, before.ruleset) << "the host's nft ruleset changed";
}

// The last line of a script's stdout as JSON (its --json object), or a discarded value.
inline nlohmann::json last_json_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return nlohmann::json::parse(last, nullptr, false);
}

inline std::vector<std::vector<double>> trajectory(const std::string& run_dir, int agent) {
  const nlohmann::json rep = read_json(run_dir + "/agent-" + std::to_string(agent) + ".report.json");
  std::vector<std::vector<double>> t;
  for (const auto& p : rep["trajectory"]) t.push_back(p.get<std::vector<double>>());
  return t;
}

// The image of this build, built once for the whole test program (the debootstrap base is reused
// when present) and removed at its end; then no image of the tests may be left.
class PodmanImage : public ::testing::Environment {
 public:
  static const std::string& tag() {
    static const std::string t = "localhost/swarm-test-" + std::to_string(::getpid()) + ":latest";
    return t;
  }
  void SetUp() override {
    ASSERT_EQ(::geteuid(), 0u) << "the container tests run podman as root (sudo ctest -L container)";
    for (const char* tool : {"podman", "podman-compose", "debootstrap", "runc", "nft", "sysctl"})
      ASSERT_FALSE(isolation::find_tool(tool).empty()) << tool << " is not installed: bash deploy/install-deps.sh";
    // Every podman command of the tests reads the shipped settings, as the scripts and swarm run do.
    ::setenv("CONTAINERS_CONF", (kPodmanDir + "/containers.conf").c_str(), 1);
    images_before_ = Host::images();
    const std::string dir = fresh_dir("podman-image");
    std::filesystem::create_directories(dir);
    Child build = Child::start({kPodmanDir + "/build-image.sh", "--bin-dir", SWARM_BIN_DIR, "--tag", tag(), "--json"},
                               dir + "/build.json");
    ASSERT_EQ(build.wait(std::chrono::seconds(900)), 0) << build.output();
    built_ = true;
    const nlohmann::json b = last_json_line(build.output());
    ASSERT_FALSE(b.is_discarded()) << build.output();
    std::printf("[ measure ] build-image.sh: base %s (%.1f s), image %.1f s, %.0f MB (base %.0f MB)\n",
                b["base_reused"].get<bool>() ? "reused" : "built", b["base_build_s"].get<double>(),
                b["image_build_s"].get<double>(), b["image_bytes"].get<double>() / 1e6,
                b["base_bytes"].get<double>() / 1e6);
  }
  void TearDown() override {
    if (built_) {
      EXPECT_EQ(isolation::run_command("podman", {"rmi", "-f", tag()}).code, 0) << "podman rmi " << tag();
    }
    EXPECT_EQ(Host::images(), images_before_) << "images left";
  }

 private:
  bool built_ = false;
  std::set<std::string> images_before_;
};

}  // namespace swarm::testing
