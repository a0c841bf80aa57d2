// What `swarm run` starts, decided before anything starts (launch_plan.hpp): the processes, their
// arguments and waves, and what a run refuses before it makes its folder.
#include "launch_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace swarm;
using launcher::LaunchPlan;
using launcher::ProcessSpec;

namespace {

// A bowl run of `agents` agents; `extra`: more top-level keys, `agents_extra`: more agents: keys.
std::string bowl(int agents, const std::string& extra = "", const std::string& agents_extra = "") {
  return "name: bowl\nseed: 7\nfield: {kind: bowl, center: [10, 10], weights: [1, 2]}\n"
         "noise: {kind: relative, percent: 3, distribution: uniform}\n"
         "agents:\n  count: " +
         std::to_string(agents) + "\n" + agents_extra +
         "  region: {min: [0, 0], max: [2, 2]}\n"
         "strategy: {type: gradient, step: 0.5, perturbation: 0.05}\n"
         "clock: {mode: lockstep, dt: 0.1}\nstop: {max_steps: 150, distance_tolerance: 0.5}\n" +
         extra;
}

LaunchPlan plan(const std::string& yaml, launcher::RunOptions opts = {}) {
  if (opts.scenario.empty()) opts.scenario = "bowl";
  return launcher::plan_launch(opts, scenario::parse_scenario(yaml, "bowl.yaml"), "bowl.yaml");
}

std::vector<std::string> names(const LaunchPlan& p) {
  std::vector<std::string> out;
  for (const auto& w : p.waves)
    for (const auto& s : w.processes) out.push_back(s.name);
  return out;
}

}  // namespace

TEST(LaunchPlan, AgentsStartInWavesOfTheLaunchWaveEachWaitingForTheAgentsBelowIt) {
  launcher::RunOptions opts;
  opts.launch_wave = 4;
  const LaunchPlan p = plan(bowl(10), opts);
  ASSERT_EQ(p.waves.size(), 3u);
  EXPECT_EQ(p.waves[0].processes.size(), 4u);
  EXPECT_EQ(p.waves[2].processes.size(), 2u);
  EXPECT_EQ(p.waves[1].below, 8);
  EXPECT_EQ(p.waves[1].expected, 8);
  EXPECT_EQ(p.waves[2].below, 10);
  EXPECT_EQ(p.waves[0].timeout_s, 10);
  EXPECT_EQ(p.agent_processes, 10);
  EXPECT_EQ(p.started_agents, 10);
  EXPECT_EQ(p.participants, 13);  // the agents, the field service, the recorder and the launcher
}

TEST(LaunchPlan, PackModeStartsOneProcessPerPackNamedByItsFirstAgentWithoutAFaultFileOfItsOwn) {
  launcher::RunOptions opts;
  opts.launch_wave = 2;
  const LaunchPlan packed = plan(bowl(5, "", "  per_process: 2\n"), opts);
  EXPECT_EQ(names(packed), (std::vector<std::string>{"pack-0", "pack-2", "pack-4"}));
  ASSERT_EQ(packed.waves.size(), 2u);
  EXPECT_EQ(packed.waves[0].below, 4);
  EXPECT_EQ(packed.waves[0].timeout_s, 14);  // 10 s and 2 s per agent of a pack
  const ProcessSpec& first = packed.waves[0].processes[0];
  EXPECT_EQ(first.args, (std::vector<std::string>{"--ids", "0,1"}));
  EXPECT_FALSE(first.fault_file);
  EXPECT_EQ(packed.agent_processes, 3);
  EXPECT_EQ(packed.pack_size("pack-2"), 2u);
  EXPECT_EQ(packed.pack_size("pack-4"), 1u);
  EXPECT_EQ(packed.pack_size("agent-2"), 0u);
  EXPECT_EQ(packed.pack_of.at("agent-3"), "pack-2");
}

TEST(LaunchPlan, AnAgentsOwnArgumentsAndScriptedHelpRequestsComeAfterItsCommonArguments) {
  launcher::RunOptions opts;
  opts.agent_args = {{1, "--request-help=20:3"}, {2, "--verbose"}};
  const LaunchPlan p = plan(bowl(3, "script:\n  - {step: 40, agent: 1, request_help: 3}\n"), opts);
  const ProcessSpec& a1 = p.waves[0].processes[1];
  EXPECT_EQ(a1.name, "agent-1");
  EXPECT_EQ(a1.program, "swarm-agent");
  EXPECT_EQ(a1.args, (std::vector<std::string>{"--id", "1"}));
  EXPECT_EQ(a1.tail, (std::vector<std::string>{"--request-help=20:3", "--request-help=40:3"}));
  EXPECT_TRUE(a1.fault_file);
  EXPECT_TRUE(p.waves[0].processes[0].tail.empty());
}

TEST(LaunchPlan, TheRecorderHasNoFaultFileAndTheFieldServiceGetsTheStartTimeout) {
  launcher::RunOptions opts;
  opts.scenario = "my.yaml";
  opts.start_timeout_s = 30;
  const LaunchPlan p = plan(bowl(3), opts);
  EXPECT_EQ(p.recorder.args, (std::vector<std::string>{"--command-line", "swarm run my.yaml"}));
  EXPECT_FALSE(p.recorder.fault_file);
  EXPECT_EQ(p.field_service.program, "swarm-field-service");
  EXPECT_EQ(p.field_service.args[0], "--start-timeout");
  EXPECT_EQ(std::stod(p.field_service.args[1]), 30.0);
  EXPECT_TRUE(p.field_service.fault_file);
}

TEST(LaunchPlan, ExternalAgentsAreNotStartedButTheirWaveStillWaitsForTheOthers) {
  const LaunchPlan p = plan(bowl(4, "", "  external: [1]\n"));
  EXPECT_EQ(names(p), (std::vector<std::string>{"agent-0", "agent-2", "agent-3"}));
  EXPECT_EQ(p.started_agents, 3);
  EXPECT_EQ(p.waves[0].expected, 3);
}

TEST(LaunchPlan, SecureModeMakesAnIdentityForEveryProcessAndEveryProcessIsToldSo) {
  launcher::RunOptions opts;
  opts.secure = true;
  const LaunchPlan p = plan(bowl(2), opts);
  EXPECT_EQ(p.credential_processes,
            (std::vector<std::string>{"field_service", "recorder", "launcher", "agent-0", "agent-1"}));
  const auto args = launcher::common_args(p, "RUN/scenario.yaml", "RUN", "info", 12);
  EXPECT_EQ(args,
            (std::vector<std::string>{"--scenario", "RUN/scenario.yaml", "--agents", "2", "--seed", "7", "--run-dir",
                                      "RUN", "--log-level", "info", "--domain", "12", "--security", "secure"}));
  EXPECT_TRUE(plan(bowl(2)).credential_processes.empty());
}

TEST(LaunchPlan, ARestartedAgentResumesAtItsLastPoseInAProcessOfItsOwn) {
  launcher::RunOptions opts;
  opts.agent_args = {{2, "--verbose"}};
  const LaunchPlan p = plan(bowl(3, "script:\n  - {step: 40, agent: 2, request_help: 3}\n"), opts);
  const ProcessSpec c = launcher::restart_spec(p, opts, "agent-2", 1, Vec3(1.5, 2.0, 0.0));
  EXPECT_EQ(c.args, (std::vector<std::string>{"--id", "2", "--incarnation", "1"}));
  // (the scripted request is not asked again)
  EXPECT_EQ(c.tail, (std::vector<std::string>{"--start-at=1.5,2,0", "--verbose"}));
  EXPECT_TRUE(launcher::restart_spec(p, opts, "agent-0", 3, std::nullopt).tail.empty());
  EXPECT_EQ(launcher::restart_spec(p, opts, "recorder", 1, std::nullopt).program, "swarm-recorder");
}

TEST(LaunchPlan, ANetworkLayerFaultIsRefusedWithoutIsolation) {
  const std::string yaml =
      bowl(3, "faults:\n  - {kind: partition, agents: [0], step: 10, steps: 20, layer: network}\n");
  try {
    (void)plan(yaml);
    FAIL() << "a network-layer fault was accepted without --isolation";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("faults[0].layer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--isolation netns"), std::string::npos) << e.what();
  }
  launcher::RunOptions netns;
  netns.isolation = "netns";
  EXPECT_NO_THROW((void)plan(yaml, netns));
}

TEST(LaunchPlan, AFaultAimedAtAnAgentTheRunDoesNotHaveIsRefused) {
  scenario::Scenario sc =
      scenario::parse_scenario(bowl(8, "faults:\n  - {kind: kill, step: 10, target: agent-7}\n"), "bowl.yaml");
  launcher::RunOptions opts;
  opts.scenario = "bowl";
  EXPECT_NO_THROW((void)launcher::plan_launch(opts, sc, "bowl.yaml"));
  sc.agents.count = 3;  // (as after --agents 3)
  EXPECT_THROW((void)launcher::plan_launch(opts, sc, "bowl.yaml"), scenario::ScenarioError);
}

TEST(LaunchPlan, AnExternalAgentOutsideTheRunOrInSecureModeIsRefused) {
  scenario::Scenario sc = scenario::parse_scenario(bowl(3), "bowl.yaml");
  sc.agents.external = {5};  // (as after --agents made the run smaller)
  launcher::RunOptions opts;
  opts.scenario = "bowl";
  EXPECT_THROW((void)launcher::plan_launch(opts, sc, "bowl.yaml"), scenario::ScenarioError);
  sc.agents.external = {1};
  EXPECT_NO_THROW((void)launcher::plan_launch(opts, sc, "bowl.yaml"));
  opts.secure = true;
  EXPECT_THROW((void)launcher::plan_launch(opts, sc, "bowl.yaml"), scenario::ScenarioError);
}

TEST(LaunchPlan, AnUnknownIsolationOrOneWithADdsConfigOfTheUsersIsRefused) {
  launcher::RunOptions opts;
  opts.isolation = "vm";
  EXPECT_THROW((void)plan(bowl(3), opts), scenario::ScenarioError);
  opts.isolation = "netns";
  opts.dds_config = "my.xml";
  try {
    (void)plan(bowl(3), opts);
    FAIL() << "--isolation netns was accepted with --dds-config";
  } catch (const scenario::ScenarioError& e) {  // (exit 2, as every refusal before the run starts)
    EXPECT_EQ(e.key(), "--isolation");
    EXPECT_NE(e.message().find("drop --dds-config"), std::string::npos) << e.what();
  }
}

TEST(LaunchPlan, Ros2NamingAddsItsFlagAndIsRefusedInSecureMode) {
  const std::string yaml = bowl(2, "dds: {naming: ros2}\n");
  const auto args = launcher::common_args(plan(yaml), "S", "R", "debug", 3);
  EXPECT_EQ(std::vector<std::string>(args.end() - 2, args.end()), (std::vector<std::string>{"--dds-naming", "ros2"}));
  launcher::RunOptions opts;
  opts.secure = true;
  EXPECT_THROW((void)plan(yaml, opts), scenario::ScenarioError);
}
