// `swarm run --isolation netns` end to end (root): every process in a namespace of its own gives
// the same lock-step trajectories as the in-process simulation, and nothing of the run's network
// is left after the end, after Ctrl-C, and after SIGKILL of the launcher followed by `swarm clean`
// or by the next `swarm run`.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "../integration/swarm_process.hpp"
#include "swarm/isolation/command.hpp"
#include "swarm/isolation/netns.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/sim/simulation.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using isolation::run_command;
using nlohmann::json;

namespace {

struct Host {
  std::set<std::string> links;
  std::string ruleset;
  static Host take() {
    Host h;
    std::istringstream in(run_command("ip", {"-o", "link", "show"}).output);
    for (std::string line; std::getline(in, line);) {
      const auto a = line.find(": "), b = line.find(':', a + 2);
      if (a != std::string::npos && b != std::string::npos) h.links.insert(line.substr(a + 2, b - a - 2));
    }
    h.ruleset = run_command("nft", {"list", "ruleset"}).output;
    return h;
  }
};

std::vector<std::string> netns_named(const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(run_command("ip", {"netns", "list"}).output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix + "-", 0) == 0) out.push_back(line.substr(0, line.find(' ')));
  return out;
}

// The run's prefix, from RUN_DIR/isolation.json (written once its network is up).
std::string wait_for_prefix(const std::string& run_dir, std::chrono::seconds timeout = 30s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream f(run_dir + "/isolation.json");
    const json j = json::parse(f, nullptr, false);
    if (!j.is_discarded() && j.contains("prefix")) return j["prefix"].get<std::string>();
    std::this_thread::sleep_for(20ms);
  }
  return {};
}

// Waits until the run's recorder has stored poses of `agents` agents (RUN_DIR/recorder.seen.json):
// the run is under way.
bool wait_for_recorded_poses(const std::string& run_dir, std::size_t agents, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream f(run_dir + "/recorder.seen.json");
    const json j = json::parse(f, nullptr, false);
    if (!j.is_discarded() && j.is_object() && j.value("poses_from", json::array()).size() >= agents) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

// A wall-clock scenario that runs until it is stopped.
std::string endless_scenario(const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/endless.yaml";
  std::ofstream f(file);
  f << "name: endless\nseed: 3\nfield: {kind: bowl}\nnoise: {kind: none}\n"
       "agents: {count: 3, region: {min: [0, 0], max: [1, 1]}, max_step: 0.05}\n"
       "strategy: {type: gradient, step: 0.01}\nclock: {mode: wallclock, rate_hz: 10}\n"
       "stop: {max_steps: 100000, distance_tolerance: 0.01}\n";
  return file;
}

// Starts an endless isolated run and waits until its 5 processes run; returns the launcher and prefix.
std::pair<Child, std::string> start_endless(const std::string& dir) {
  const std::string file = endless_scenario(dir);
  Child c =
      Child::start({bin("swarm"), "run", file, "--isolation", "netns", "--json", "--quiet", "--out", dir + "/run"},
                   dir + "/out.txt");
  const std::string prefix = wait_for_prefix(dir + "/run");
  for (int i = 0; i < 500 && processes_mentioning(dir + "/run").size() < 5; ++i) std::this_thread::sleep_for(20ms);
  return {c, prefix};
}

class IsolatedRun : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string why = isolation::unavailable_reason(); !why.empty()) GTEST_SKIP() << why;
    before_ = Host::take();
  }
  // Nothing of the run's network is left, and the host's network is as it was.
  void expect_nothing_left(const std::string& prefix) {
    EXPECT_TRUE(netns_named(prefix).empty()) << "namespaces left: " << run_command("ip", {"netns", "list"}).output;
    const Host after = Host::take();
    EXPECT_EQ(after.links, before_.links) << "the host's interfaces changed";
    EXPECT_EQ(after.ruleset, before_.ruleset) << "the host's nft ruleset changed";
    EXPECT_FALSE(std::filesystem::exists(isolation::default_state_dir() + "/" + prefix + ".json")) << "state file left";
  }
  Host before_;
};

}  // namespace

TEST_F(IsolatedRun, BowlInNamespacesGivesTheSameTrajectoriesAsTheSimulationAndLeavesNothing) {
  const std::string dir = fresh_dir("netns-bowl");
  Child c = Child::start({bin("swarm"), "run", "bowl", "--isolation", "netns", "--json", "--quiet", "--out", dir},
                         dir + ".stdout");
  const int rc = c.wait(120s);
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << c.output();
  ASSERT_EQ(rc, 0) << s.dump(2);
  EXPECT_TRUE(s["converged"].get<bool>());
  EXPECT_EQ(s["invariant_violations"].get<int>(), 0);
  EXPECT_EQ(s["isolation"]["mode"], "netns");
  EXPECT_EQ(s["isolation"]["namespaces"].get<int>(), 3 + 3 + 1)
      << "3 agents, field service, recorder, observer, switch";
  EXPECT_TRUE(s["recording"]["recorded_everything"].get<bool>()) << s["recording"].dump(2);
  std::printf("[ measure ] swarm run bowl --isolation netns: setup %.3f s, teardown %.3f s, wall %.2f s\n",
              s["isolation"]["setup_s"].get<double>(), s["isolation"]["teardown_s"].get<double>(),
              s["wall_time_s"].get<double>());

  const scenario::Scenario sc = scenario::load_scenario_file(scenario_path("bowl"));
  const sim::EpisodeResult sim = sim::run_episode(sc);
  EXPECT_EQ(s["steps"].get<std::uint64_t>(), sim.steps);
  for (int i = 0; i < sc.agents.count; ++i) {
    EXPECT_EQ(trajectory_difference(dir, static_cast<std::size_t>(i), sim.trajectories[i]), "");
    // It really ran in its namespace, with its generated config.
    std::ifstream log(dir + "/agent-" + std::to_string(i) + ".log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("dds/agent-" + std::to_string(i) + ".xml"), std::string::npos) << "agent " << i;
  }
  const json iso = read_json(dir + "/isolation.json");
  std::set<std::string> addresses;
  for (const auto& m : iso["members"]) addresses.insert(m["address"].get<std::string>());
  EXPECT_EQ(addresses.size(), 6u) << "one address per process";
  EXPECT_TRUE(processes_mentioning(dir).empty());
  expect_nothing_left(iso["prefix"].get<std::string>());
}

TEST_F(IsolatedRun, NetworkPartitionsAndDropsCutPacketsForTheirWindowAndAreRemoved) {
  // Wall-clock at 20 Hz (a lock-step bowl run is over in a fraction of a second, before the
  // launcher's observer sees step 5): agent 0 is cut from agents 1 and 2 by nft in their
  // namespaces for steps 10-29, and 30% of agent 2's packets are dropped for steps 15-34. The
  // windows are shorter than the DDS lease, so every agent stays known and the run goes on.
  const std::string dir = fresh_dir("netns-partition");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/bowl-partition.yaml";
  {
    std::ofstream out(file);
    out << "name: bowl-partition\nseed: 3\nfield: {kind: bowl}\nnoise: {kind: none}\n"
           "agents: {count: 3, region: {min: [0, 0], max: [1, 1]}, max_step: 0.05}\n"
           "strategy: {type: gradient, step: 0.01}\nclock: {mode: wallclock, rate_hz: 20}\n"
           "stop: {max_steps: 60, distance_tolerance: 0.01}\n"
           "faults:\n  - {kind: partition, agents: [0], step: 10, steps: 20, layer: network}\n"
           "  - {kind: drop, target: agent-2, fraction: 0.3, step: 15, steps: 20, layer: network}\n";
  }
  Child c =
      Child::start({bin("swarm"), "run", file, "--isolation", "netns", "--json", "--quiet", "--out", dir + "/run"},
                   dir + "/out.txt");
  const int rc = c.wait(120s);
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << c.output();
  EXPECT_EQ(s["reason"], "max_steps") << s.dump(2);
  EXPECT_TRUE(s["process_failures"].empty()) << s.dump(2);
  EXPECT_EQ(s["invariant_violations"].get<int>(), 0) << s["violations"].dump(2);
  EXPECT_EQ(rc, 1) << "a run that stops at max_steps exits 1 (did not converge)";
  ASSERT_EQ(s["faults"].size(), 4u) << s["faults"].dump(2);
  std::map<std::string, std::uint64_t> dropped;                         // fault kind -> packets dropped in its window
  std::map<std::string, std::pair<std::int64_t, std::int64_t>> window;  // fault kind -> (cut, healed) steps
  for (const auto& f : s["faults"]) {
    EXPECT_EQ(f["detail"]["layer"], "network") << f.dump(2);
    if (f["kind"] == "fault_ended") {
      ASSERT_TRUE(f["detail"].contains("dropped_packets")) << f.dump(2);
      dropped[f["detail"]["of"].get<std::string>()] = f["detail"]["dropped_packets"].get<std::uint64_t>();
      window[f["detail"]["of"].get<std::string>()].second = f["step"].get<std::int64_t>();
    } else {
      EXPECT_EQ(f["kind"], "fault_injected") << f.dump(2);
      window[f["detail"]["fault"].get<std::string>()].first = f["step"].get<std::int64_t>();
    }
  }
  EXPECT_GE(window["partition"].first, 10);
  EXPECT_GE(window["partition"].second - window["partition"].first, 20);
  EXPECT_GT(dropped["partition"], 0u) << "nft dropped nothing between the sides";
  EXPECT_GT(dropped["drop"], 0u) << "nft dropped none of agent-2's packets";
  std::printf(
      "[ measure ] nft, 20 Hz: partition of agent 0 for steps %lld-%lld dropped %llu packets; 30%% of agent 2's "
      "for steps %lld-%lld: %llu\n",
      static_cast<long long>(window["partition"].first), static_cast<long long>(window["partition"].second),
      static_cast<unsigned long long>(dropped["partition"]), static_cast<long long>(window["drop"].first),
      static_cast<long long>(window["drop"].second), static_cast<unsigned long long>(dropped["drop"]));
  EXPECT_TRUE(processes_mentioning(dir).empty());
  expect_nothing_left(read_json(dir + "/run/isolation.json")["prefix"].get<std::string>());
}

TEST(IsolatedRunOptions, ANetworkPartitionWithoutNamespacesIsRefusedBeforeAnythingStarts) {
  const std::string dir = fresh_dir("netns-partition-refused");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/bowl-partition.yaml";
  {
    std::ifstream in(scenario_path("bowl"));
    std::ofstream out(file);
    out << in.rdbuf() << "\nfaults:\n  - {kind: partition, agents: [0], step: 5, steps: 15, layer: network}\n";
  }
  // (through a shell, for the error on stderr)
  Child c = Child::start({"/bin/sh", "-c", bin("swarm") + " run " + file + " --quiet --out " + dir + "/run 2>&1"},
                         dir + "/out.txt");
  const int rc = c.wait(60s);
  EXPECT_EQ(rc, 2) << c.output();
  EXPECT_NE(c.output().find("--isolation netns"), std::string::npos) << c.output();
  EXPECT_NE(c.output().find("faults[0].layer"), std::string::npos) << c.output();
  EXPECT_TRUE(processes_mentioning(dir).empty());
}

TEST_F(IsolatedRun, CtrlCRemovesEveryNamespace) {
  const std::string dir = fresh_dir("netns-interrupt");
  auto [c, prefix] = start_endless(dir);
  ASSERT_FALSE(prefix.empty());
  EXPECT_EQ(netns_named(prefix).size(), 7u) << "switch, observer, recorder, field service, 3 agents";
  EXPECT_GE(processes_mentioning(dir + "/run").size(), 5u);
  ASSERT_TRUE(wait_for_recorded_poses(dir + "/run", 3, 60s)) << "the run never got under way";
  ::kill(c.pid, SIGINT);
  EXPECT_EQ(c.wait(30s), 130);
  EXPECT_TRUE(processes_mentioning(dir + "/run").empty());
  expect_nothing_left(prefix);
}

TEST_F(IsolatedRun, AfterSigkillOfTheLauncherSwarmCleanRemovesTheLeftovers) {
  const std::string dir = fresh_dir("netns-kill-clean");
  auto [c, prefix] = start_endless(dir);
  ASSERT_FALSE(prefix.empty());
  ::kill(c.pid, SIGKILL);
  c.wait(10s);
  for (int i = 0; i < 250 && !processes_mentioning(dir + "/run").empty(); ++i) std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(processes_mentioning(dir + "/run").empty()) << "the children die with the launcher";
  ASSERT_EQ(netns_named(prefix).size(), 7u) << "a killed launcher leaves its namespaces (what swarm clean is for)";
  Child clean = Child::start({bin("swarm"), "clean", "--json"}, dir + "/clean.txt");
  EXPECT_EQ(clean.wait(30s), 0) << clean.output();
  const json r = json::parse(clean.output(), nullptr, false);
  ASSERT_FALSE(r.is_discarded()) << clean.output();
  std::set<std::string> removed;
  for (const auto& n : r["removed_namespaces"]) removed.insert(n.get<std::string>());
  for (const auto& n : {"switch", "observer", "recorder", "field_service", "agent-0", "agent-1", "agent-2"})
    EXPECT_TRUE(removed.count(prefix + "-" + n)) << n;
  expect_nothing_left(prefix);
}

TEST_F(IsolatedRun, AfterSigkillOfTheLauncherTheNextRunRemovesTheLeftovers) {
  const std::string dir = fresh_dir("netns-kill-next");
  auto [c, prefix] = start_endless(dir);
  ASSERT_FALSE(prefix.empty());
  ::kill(c.pid, SIGKILL);
  c.wait(10s);
  ASSERT_EQ(netns_named(prefix).size(), 7u);
  Child next =
      Child::start({bin("swarm"), "run", "bowl", "--isolation", "netns", "--json", "--quiet", "--out", dir + "/next"},
                   dir + "/next.txt");
  EXPECT_EQ(next.wait(120s), 0) << next.output();
  expect_nothing_left(prefix);
  expect_nothing_left(wait_for_prefix(dir + "/next", 1s));
}

TEST_F(IsolatedRun, IsolationAndAnExplicitDdsConfigAreRefusedTogether) {
  const std::string dir = fresh_dir("netns-refuse");
  Child c = Child::start({bin("swarm"), "run", "bowl", "--isolation", "netns", "--dds-config",
                          std::string(SWARM_SOURCE_DIR) + "/deploy/cyclonedds.xml", "--out", dir},
                         dir + ".stdout");
  EXPECT_EQ(c.wait(30s), 2);
  EXPECT_FALSE(std::filesystem::exists(dir));
}
