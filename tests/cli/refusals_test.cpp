// What `swarm run` refuses before it has a run folder, a DDS domain or credentials (a fault that
// does not validate, a network-layer fault without --isolation, external agents the run cannot
// have), refused alike by `swarm validate` and `swarm run --dry-run`, with the run's message and
// exit code, leaving no folder and no process; and pack mode's bad sizes on the command line.
// Runs the built binary; nothing here starts a swarm.
#include <gtest/gtest.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "swarm_cli.hpp"

namespace fs = std::filesystem;
using namespace swarm::testing;

namespace {

// The processes a command left behind. This test process is the subreaper of everything it
// starts, so a process that a swarm started and did not end is reparented here when the swarm
// exits: a child of ours that is still there.
std::vector<pid_t> left_behind() {
  while (::waitpid(-1, nullptr, WNOHANG) > 0) {}  // (those that ended)
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = slurp(e.path() / "stat");  // "PID (COMM) STATE PPID ..."
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == ::getpid())
      out.push_back(std::stoi(name));
  }
  return out;
}

// One refusal: a scenario, the run flags that make it one, and what every command must say.
struct Refusal {
  const char* name;
  const char* file;  // written into the test's folder, named by its relative path
  const char* yaml;
  std::vector<std::string> flags;
  const char* key;
  const char* says;  // the message after "FILE: KEY: "
};

const Refusal kRefusals[] = {
    {"AFaultAimedAtAnAgentTheRunDoesNotHave",
     "kill.yaml",
     "name: kill\nfield: {kind: bowl}\nagents: {count: 8, region: {min: [0, 0], max: [4, 4]}}\n"
     "stop: {max_steps: 20}\nfaults:\n  - {kind: kill, step: 10, target: agent-7}\n",
     {"--agents", "3"},
     "faults[0].target",
     "agent-7: the run has agents 0..2"},
    {"ANetworkLayerFaultWithoutIsolation",
     "net.yaml",
     "name: net\nfield: {kind: bowl}\nagents: {count: 3, region: {min: [0, 0], max: [4, 4]}}\n"
     "stop: {max_steps: 20}\nfaults:\n  - {kind: partition, agents: [0], step: 10, steps: 20, layer: network}\n",
     {},
     "faults[0].layer",
     "a network-layer fault drops packets in the processes' network namespaces: run with --isolation netns or "
     "--isolation container"},
    {"AnExternalAgentOutsideTheRun",
     "ext.yaml",
     "name: ext\nfield: {kind: bowl}\nagents: {count: 8, region: {min: [0, 0], max: [4, 4]}, external: [5]}\n"
     "stop: {max_steps: 20}\n",
     {"--agents", "3"},
     "agents.external",
     "agent 5 is not one of the run's 3 agents"},
    {"AnExternalAgentInSecureMode",
     "ext.yaml",
     "name: ext\nfield: {kind: bowl}\nagents: {count: 8, region: {min: [0, 0], max: [4, 4]}, external: [5]}\n"
     "stop: {max_steps: 20}\n",
     {"--secure"},
     "agents.external",
     "external agents need plain mode (no --secure)"},
};

void PrintTo(const Refusal& r, std::ostream* os) { *os << r.name; }

std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

class EarlyRefusal : public ::testing::TestWithParam<Refusal> {
 protected:
  static void SetUpTestSuite() { ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0); }

  void SetUp() override {
    dir_ = scratch(std::string("refusal-") + GetParam().name);
    std::ofstream(dir_ / GetParam().file) << GetParam().yaml;
  }
  void TearDown() override {
    // (a killed process's own children come to us in turn)
    for (auto left = left_behind(); !left.empty(); left = left_behind())
      for (const pid_t pid : left) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
      }
    fs::remove_all(dir_);
  }

  // `swarm ARGS` in the test's folder, with nothing made or left: no run folder (neither --out
  // nor runs/) and no process.
  Result refused(const std::vector<std::string>& args) {
    const Result r = run_swarm(args, dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "a refused command made the run folder";
    EXPECT_FALSE(fs::exists(dir_ / "runs")) << "a refused command made runs/";
    EXPECT_TRUE(left_behind().empty()) << "a refused command left a process running";
    return r;
  }
  std::string line() const {
    return std::string("error: ") + GetParam().file + ": " + GetParam().key + ": " + GetParam().says + "\n";
  }

  fs::path dir_;
};

}  // namespace

TEST_P(EarlyRefusal, IsTheRunsRefusalInValidateAndDryRunWithTheSameMessageAndExitCode) {
  const Refusal& c = GetParam();
  const std::vector<std::string> run = cat({"run", c.file, "--out", "out"}, c.flags);
  const Result ran = refused(run);
  ASSERT_NE(ran.err.find(line()), std::string::npos) << ran.err;
  const Result dry = refused(cat(run, {"--dry-run"}));
  EXPECT_EQ(dry.err, ran.err);
  EXPECT_TRUE(dry.out.empty()) << dry.out;
  const Result validated = refused(cat({"validate", c.file}, c.flags));
  EXPECT_EQ(validated.err, line() + "1 error\n");
}

TEST_P(EarlyRefusal, IsTheErrorOfValidateAndDryRunJson) {
  const Refusal& c = GetParam();
  const auto dry =
      nlohmann::json::parse(refused(cat({"run", c.file, "--out", "out", "--dry-run", "--json"}, c.flags)).out);
  EXPECT_EQ(dry["exit_code"], 2);
  EXPECT_EQ(dry["error"]["kind"], "bad_input");
  EXPECT_EQ(dry["error"]["file"], c.file);
  EXPECT_EQ(dry["error"]["key"], c.key);
  EXPECT_EQ(dry["error"]["reason"], c.says);
  const auto validated = nlohmann::json::parse(refused(cat({"validate", c.file, "--json"}, c.flags)).out);
  EXPECT_FALSE(validated["valid"].get<bool>());
  ASSERT_EQ(validated["errors"].size(), 1u) << validated.dump();
  EXPECT_EQ(validated["errors"][0]["key"], c.key);
  EXPECT_EQ(validated["errors"][0]["message"], c.says);
  EXPECT_FALSE(validated.contains("plan"));
}

INSTANTIATE_TEST_SUITE_P(Cli, EarlyRefusal, ::testing::ValuesIn(kRefusals),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ValidateRunFlags, TheFlagsThatMakeAScenarioRunnableMakeItValid) {
  const fs::path dir = scratch("refusal-flags");
  std::ofstream(dir / "net.yaml") << kRefusals[1].yaml;
  std::ofstream(dir / "ext.yaml") << kRefusals[2].yaml;
  EXPECT_EQ(run_swarm({"validate", "net.yaml", "--isolation", "netns"}, dir).code, 0);
  EXPECT_EQ(run_swarm({"validate", "ext.yaml"}, dir).code, 0);
  const Result container = run_swarm({"validate", "ext.yaml", "--isolation", "container"}, dir);
  EXPECT_EQ(container.code, 2);
  EXPECT_NE(container.err.find("ext.yaml: agents.external: external agents cannot reach a container run's internal "
                               "network: run without --isolation container"),
            std::string::npos)
      << container.err;
  fs::remove_all(dir);
}

// ---- pack mode on the command line (--agents-per-process) -----------------------------------

TEST(PackModeFlag, ABadSizeIsRefusedNamingTheFlagAndTheRange) {
  const fs::path dir = scratch("pack-flag");
  for (const std::string v : {"0", "-1", "1.5", "four", "1001", ""}) {
    const std::string got = v.empty() ? "nothing" : v;
    for (const std::string cmd : {"run", "validate"}) {
      const Result r = run_swarm({cmd, "bowl", "--agents-per-process", v, "--out", "out"}, dir);
      EXPECT_EQ(r.code, 2) << cmd << " '" << v << "': " << r.err;
      EXPECT_NE(r.err.find("--agents-per-process: must be a whole number from 1 to 1000, got " + got),
                std::string::npos)
          << cmd << " '" << v << "': " << r.err;
    }
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(PackModeFlag, MorePacksThanADdsDomainHoldsAreRefusedWithTheLimitOfThatSize) {
  const Result r = run_swarm({"run", "bowl", "--agents-per-process", "2", "--agents", "495", "--dry-run"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--agents: at most 494 agents with agents.per_process 2 (247 processes of 2 agents: a DDS "
                       "domain holds 250 participants), got 495"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(run_swarm({"run", "bowl", "--agents-per-process", "2", "--agents", "494", "--dry-run"}).code, 0);
  const Result many = run_swarm({"validate", "bowl", "--agents-per-process", "100", "--agents", "10001"});
  EXPECT_EQ(many.code, 2);
  EXPECT_NE(many.err.find("--agents: at most 10000 agents in pack mode (agents.per_process 100), got 10001"),
            std::string::npos)
      << many.err;
}

TEST(PackModeFlag, PackModeWhereItCannotWorkIsRefusedNamingTheFlag) {
  for (const std::vector<std::string>& with :
       std::vector<std::vector<std::string>>{{"--secure"}, {"--isolation", "netns"}, {"--agent-arg", "1:--verbose"}}) {
    const Result r = run_swarm(cat({"validate", "bowl", "--agents-per-process", "2"}, with));
    EXPECT_EQ(r.code, 2) << with[0];
    EXPECT_NE(r.err.find("error: swarm run: --agents-per-process: "), std::string::npos) << with[0] << ": " << r.err;
  }
}
