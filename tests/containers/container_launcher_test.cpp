// `swarm run --isolation container`, for real (label container: root, podman, runc, debootstrap):
// the launcher starts every process as a podman container of the image of this build, on an
// internal podman network made for the run. A lock-step thesis run gives the process run's
// trajectories with a complete recording; a container kill (podman kill) and a network partition
// (nft inside the containers' namespaces) recover as the process fault runs do; Ctrl-C, SIGKILL of
// the launcher + `swarm clean`, and every end leave the host as it was (no container or network of
// the run, net.ipv4.ip_forward and the nft ruleset unchanged, no process of the run). Nothing here
// skips: a machine without podman fails, naming what is missing.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <set>
#include <thread>

#include "../reliability/recovery.hpp"
#include "podman_host.hpp"

using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;
using swarm::isolation::run_command;

namespace {

struct SwarmRun {
  int rc = -1;
  json summary;
  std::string dir;
};

// `swarm run SCENARIO --json --quiet --out DIR` with `extra` flags.
SwarmRun swarm_run(const std::string& scenario, const std::string& dir, const std::vector<std::string>& extra = {},
                   std::chrono::seconds timeout = 300s) {
  SwarmRun r;
  r.dir = dir;
  std::filesystem::create_directories(std::filesystem::path(dir).parent_path());  // (for DIR.stdout)
  std::vector<std::string> argv{bin("swarm"), "run", scenario, "--json", "--quiet", "--out", dir};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Child c = Child::start(argv, dir + ".stdout");
  r.rc = c.wait(timeout);
  r.summary = json::parse(c.output(), nullptr, false);
  return r;
}

std::vector<std::string> in_containers() { return {"--isolation", "container", "--image", PodmanImage::tag()}; }

void expect_mission_completed(const SwarmRun& r) {
  ASSERT_FALSE(r.summary.is_discarded()) << "swarm run printed no JSON summary (exit " << r.rc << "), see " << r.dir;
  EXPECT_EQ(r.rc, 0) << "reason: " << r.summary["reason"] << "\n" << r.summary["process_failures"].dump(2);
  EXPECT_TRUE(r.summary["converged"].get<bool>()) << r.summary["reason"];
  EXPECT_EQ(r.summary["invariant_violations"].get<int>(), 0) << r.summary["violations"].dump(2);
  EXPECT_TRUE(r.summary["process_failures"].empty()) << r.summary["process_failures"].dump(2);
  EXPECT_TRUE(r.summary["recording"]["complete"].get<bool>()) << r.summary["recording"].dump(2);
  EXPECT_TRUE(processes_mentioning(r.dir).empty()) << "a process of the run is left";
}

const json* fault_event(const json& summary, const std::string& kind) {
  for (const auto& f : summary["faults"])
    if (f["kind"] == kind) return &f;
  return nullptr;
}

// The run's prefix, from RUN_DIR/isolation.json (written once its network is up).
std::string wait_for_prefix(const std::string& run_dir, std::chrono::seconds timeout = 60s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (; std::chrono::steady_clock::now() < deadline; std::this_thread::sleep_for(50ms)) {
    std::ifstream f(run_dir + "/isolation.json");
    const json j = json::parse(f, nullptr, false);
    if (!j.is_discarded() && j.contains("prefix")) return j["prefix"].get<std::string>();
  }
  return {};
}

std::set<std::string> running_containers_of(const std::string& prefix) {
  return lines_of("podman", {"ps", "--filter", "label=io.swarm.run=" + prefix, "--filter", "status=running", "--format",
                             "{{.Names}}"});
}

// A wall-clock scenario of 3 agents that runs until it is stopped, started as containers; returns
// once its 6 containers (observer, recorder, field service, 3 agents) run.
std::pair<Child, std::string> start_endless(const std::string& dir) {
  const std::string file =
      write_scenario(dir, "endless",
                     "name: endless\nseed: 3\nfield: {kind: bowl}\nnoise: {kind: none}\n"
                     "agents: {count: 3, region: {min: [0, 0], max: [1, 1]}, max_step: 0.05}\n"
                     "strategy: {type: gradient, step: 0.01}\nclock: {mode: wallclock, rate_hz: 10}\n"
                     "stop: {max_steps: 100000, distance_tolerance: 0.01}\n");
  std::vector<std::string> argv{bin("swarm"), "run", file, "--json", "--quiet", "--out", dir + "/run"};
  for (const auto& a : in_containers()) argv.push_back(a);
  Child c = Child::start(argv, dir + "/out.txt");
  const std::string prefix = wait_for_prefix(dir + "/run");
  for (int i = 0; i < 600 && running_containers_of(prefix).size() < 6; ++i) std::this_thread::sleep_for(100ms);
  return {c, prefix};
}

class ContainerLauncher : public ::testing::Test {
 protected:
  void SetUp() override { before_ = Host::take(); }
  Host before_;
};

}  // namespace

TEST_F(ContainerLauncher,
       ALockStepThesisRunAsContainersConvergesWithTheProcessRunsTrajectoriesAndLeavesTheHostAsItWas) {
  const std::string dir = fresh_dir("launcher-containers");
  const SwarmRun c = swarm_run("thesis-6.3.3-p0.90", dir + "/containers", in_containers());
  expect_mission_completed(c);
  ASSERT_FALSE(c.summary.is_discarded());
  const json& iso = c.summary["isolation"];
  EXPECT_EQ(iso["mode"], "container") << iso.dump(2);
  EXPECT_EQ(iso["containers"].get<int>(), 8) << "observer, recorder, field service, 5 agents";
  for (const auto& a : c.summary["agents"])
    EXPECT_EQ(a["container"], iso["prefix"].get<std::string>() + "-agent-" + std::to_string(a["id"].get<int>()));
  // Each agent really ran in its container: PID 1 there, with the config of its eth0 and peers.
  for (int i = 0; i < 5; ++i) {
    std::ifstream log(dir + "/containers/agent-" + std::to_string(i) + ".log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("swarm-agent pid 1 "), std::string::npos) << "agent " << i;
  }
  std::printf(
      "[ measure ] swarm run --isolation container, 5 agents: %.1f s wall (network + observer's container %.1f s, "
      "every agent saw every other %.1f s after the start, teardown %.1f s)\n",
      c.summary["wall_time_s"].get<double>(), iso["setup_s"].get<double>(),
      c.summary["startup"]["all_agents_ready_s"].is_null() ? -1.0
                                                           : c.summary["startup"]["all_agents_ready_s"].get<double>(),
      iso["teardown_s"].get<double>());

  const SwarmRun p = swarm_run("thesis-6.3.3-p0.90", dir + "/process");
  expect_mission_completed(p);
  EXPECT_EQ(c.summary["steps"], p.summary["steps"]);
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(trajectory(dir + "/containers", i), trajectory(dir + "/process", i))
        << "agent " << i << ": the containers' trajectory differs";
  expect_host_as_before(before_);
}

TEST_F(ContainerLauncher, AKilledAgentContainerLeavesTheGroupOfFourAsTheKilledProcessDoes) {
  const std::string dir = fresh_dir("launcher-kill");
  const SwarmRun c = swarm_run("fault-kill-member", dir + "/containers", in_containers());
  expect_mission_completed(c);
  ASSERT_FALSE(c.summary.is_discarded());
  const json* kill = fault_event(c.summary, "fault_injected");
  ASSERT_TRUE(kill) << c.summary["faults"].dump(2);
  EXPECT_EQ((*kill)["detail"]["process"], "agent-4");
  EXPECT_EQ((*kill)["detail"]["container"], c.summary["isolation"]["prefix"].get<std::string>() + "-agent-4")
      << "podman kill";
  EXPECT_EQ((*kill)["step"].get<int>(), 120) << "a planned fault holds the world at its step";
  // In lock-step the group's lease counts in the world's steps too (docs/GROUP_FORMATION.md, "Time:
  // lock-step and real time"): the leader removes the dead member once DDS reports it gone (5 s
  // participant lease) or the world leaves it behind, as in the process run (FaultRuns).
  const auto lost = [](const json& summary) {
    const auto changes = group_changes(summary);
    return any_contains(changes, "member 4 lost") || any_contains(changes, "lease expired for [4]");
  };
  EXPECT_TRUE(lost(c.summary)) << c.summary["groups"].dump(2);

  const SwarmRun p = swarm_run("fault-kill-member", dir + "/process");
  expect_mission_completed(p);
  EXPECT_TRUE(lost(p.summary)) << p.summary["groups"].dump(2);
  const auto rc = recovery_of(c.dir), rp = recovery_of(p.dir);
  ASSERT_TRUE(rc && rp && rc->regroup_s && rc->estimate_s);
  EXPECT_LT(*rc->regroup_s, 8.0) << "the leader removes the dead member once DDS or the world has left it behind";
  print_recovery("fault-kill-member as containers", *rc);
  print_recovery("fault-kill-member as processes", *rp);
  std::printf("[ measure ] fault-kill-member: converged at step %d as containers, %d as processes\n",
              c.summary["steps"].get<int>(), p.summary["steps"].get<int>());
  expect_host_as_before(before_);
}

TEST_F(ContainerLauncher,
       ANetworkPartitionOfContainersCutsPacketsForItsWindowAndTheMissionRecoversAsWithTheProcessPartition) {
  const std::string dir = fresh_dir("launcher-partition");
  std::vector<std::string> flags = in_containers();
  flags.insert(flags.end(), {"--set", "faults[0].layer=network"});
  const SwarmRun c = swarm_run("fault-partition", dir + "/containers", flags);
  expect_mission_completed(c);
  ASSERT_FALSE(c.summary.is_discarded());
  const json* cut = fault_event(c.summary, "fault_injected");
  const json* healed = fault_event(c.summary, "fault_ended");
  ASSERT_TRUE(cut && healed) << c.summary["faults"].dump(2);
  EXPECT_EQ((*cut)["detail"]["layer"], "network");
  EXPECT_GT((*healed)["detail"]["dropped_packets"].get<int>(), 0) << "nft dropped the packets between the sides";

  const SwarmRun p = swarm_run("fault-partition", dir + "/process");
  expect_mission_completed(p);
  const auto rc = recovery_of(c.dir), rp = recovery_of(p.dir);
  ASSERT_TRUE(rc && rp);
  print_recovery("fault-partition (network layer) as containers", *rc);
  print_recovery("fault-partition (transport layer) as processes", *rp);
  std::printf(
      "[ measure ] fault-partition: %d packets dropped by nft; converged at step %d as containers, %d as processes\n",
      (*healed)["detail"]["dropped_packets"].get<int>(), c.summary["steps"].get<int>(), p.summary["steps"].get<int>());
  expect_host_as_before(before_);
}

TEST_F(ContainerLauncher, CtrlCStopsTheContainersAndRemovesEverything) {
  const std::string dir = fresh_dir("launcher-interrupt");
  auto [c, prefix] = start_endless(dir);
  ASSERT_FALSE(prefix.empty()) << c.output();
  ASSERT_EQ(running_containers_of(prefix).size(), 6u) << c.output();
  ::kill(c.pid, SIGINT);
  EXPECT_EQ(c.wait(60s), 130) << c.output();
  EXPECT_TRUE(running_containers_of(prefix).empty());
  EXPECT_TRUE(processes_mentioning(dir + "/run").empty());
  expect_host_as_before(before_);
}

TEST_F(ContainerLauncher, AfterSigkillOfTheLauncherSwarmCleanRemovesItsContainersAndNetwork) {
  const std::string dir = fresh_dir("launcher-kill-clean");
  auto [c, prefix] = start_endless(dir);
  ASSERT_FALSE(prefix.empty()) << c.output();
  ::kill(c.pid, SIGKILL);
  c.wait(10s);
  EXPECT_FALSE(running_containers_of(prefix).empty())
      << "a killed launcher leaves its containers (what swarm clean is for)";
  Child clean = Child::start({bin("swarm"), "clean", "--json"}, dir + "/clean.txt");
  EXPECT_EQ(clean.wait(120s), 0) << clean.output();
  const json r = json::parse(clean.output(), nullptr, false);
  ASSERT_FALSE(r.is_discarded()) << clean.output();
  std::set<std::string> removed;
  for (const auto& n : r["removed_containers"]) removed.insert(n.get<std::string>());
  for (const auto& n : {"observer", "recorder", "field_service", "agent-0", "agent-1", "agent-2"})
    EXPECT_TRUE(removed.count(prefix + "-" + n)) << n << " in " << r.dump(2);
  EXPECT_EQ(r["removed_networks"], json::array({prefix}));
  for (int i = 0; i < 100 && !processes_mentioning(dir + "/run").empty(); ++i) std::this_thread::sleep_for(50ms);
  EXPECT_TRUE(processes_mentioning(dir + "/run").empty());
  expect_host_as_before(before_);
}

TEST_F(ContainerLauncher, WhatCannotWorkIsRefusedBeforeAnythingStarts) {
  const std::string dir = fresh_dir("launcher-refused");
  std::filesystem::create_directories(dir);
  // (through a shell, for the error on stderr)
  const auto refused = [&](const std::string& name, const std::string& flags) {
    Child c = Child::start(
        {"/bin/sh", "-c", bin("swarm") + " run bowl --quiet --out " + dir + "/" + name + " " + flags + " 2>&1"},
        dir + "/" + name + ".txt");
    EXPECT_EQ(c.wait(60s), 2) << c.output();
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + name)) << "nothing is written for a refused run";
    return c.output();
  };
  const std::string no_image = refused("no-image", "--isolation container --image localhost/swarm-no-such:1");
  EXPECT_NE(no_image.find("deploy/podman/build-image.sh --tag localhost/swarm-no-such:1"), std::string::npos)
      << no_image;
  const std::string dds =
      refused("dds-config", "--isolation container --image " + PodmanImage::tag() + " --dds-config " +
                                std::string(SWARM_SOURCE_DIR) + "/deploy/cyclonedds.xml");
  EXPECT_NE(dds.find("drop --dds-config"), std::string::npos) << dds;
  const std::string outside =
      refused("observers", "--isolation container --image " + PodmanImage::tag() + " --observers 1");
  EXPECT_NE(outside.find("observers.count"), std::string::npos) << outside;
  expect_host_as_before(before_);
}
