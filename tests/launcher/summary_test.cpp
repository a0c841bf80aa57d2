// The run's summary and verdict (summary.hpp), from a plan, what the observer saw and how the
// processes ended, without a run.
#include "summary.hpp"

#include <gtest/gtest.h>

#include "swarm/field/world.hpp"

using namespace swarm;
using launcher::ChildExit;
using nlohmann::json;

namespace {

const char* kBowl =
    "name: bowl\nseed: 7\nfield: {kind: bowl, center: [10, 10], weights: [1, 2]}\n"
    "noise: {kind: relative, percent: 3, distribution: uniform}\n"
    "agents:\n  count: 3\n  region: {min: [0, 0], max: [2, 2]}\n"
    "strategy: {type: gradient, step: 0.5, perturbation: 0.05}\n"
    "clock: {mode: lockstep, dt: 0.1}\nstop: {max_steps: 150, distance_tolerance: 0.5, require: any}\n";

// A plan, its world and referee, and a run of it to judge.
struct JudgedRun {
  explicit JudgedRun(scenario::Scenario sc)
      : plan(launcher::plan_launch(options(), std::move(sc), "bowl.yaml")),
        world(plan.sc.world, plan.sc.seed),
        referee(plan.sc.stop, world.field()) {
    for (int i = 0; i < plan.agents; ++i) reports.agents.push_back(nullptr);
    reports.recorded = recorded(true);
    end.run_dir = "RUN";
    end.domain = 12;
    end.security = {{"mode", "plain"}};
  }
  JudgedRun() : JudgedRun(scenario::parse_scenario(kBowl, "bowl.yaml")) {}
  static launcher::RunOptions options() {
    launcher::RunOptions o;
    o.scenario = "bowl";
    return o;
  }
  // report::after_run's object of a run the recorder finished and checked.
  static json recorded(bool everything) {
    return {{"recording",
             {{"database", "RUN/run.db"},
              {"recorded_everything", everything},
              {"missing", everything ? json::array() : json::array({"3 of 40 swarm/pose samples from agent-1"})}}},
            {"invariant_violations", nullptr},
            {"violations", json::array()},
            {"report_dir", "RUN/report"},
            {"pictures", json::array()},
            {"errors", json::array()}};
  }
  // The field service ended the mission with `reason` after `steps`; agent i ended at `at[i]`.
  void field_ended(const std::string& reason, int steps, const std::vector<Vec3>& at = {}) {
    reports.field = {{"reason", reason}, {"steps", steps}, {"topics", {{"swarm/reading", {{"written", 30}}}}}};
    for (std::size_t i = 0; i < at.size(); ++i)
      reports.agents[i] = {{"final_position", {at[i].x(), at[i].y(), at[i].z()}},
                           {"mode", "individual"},
                           {"steps", steps},
                           {"reason", reason},
                           {"rss_mb", 10.0 + static_cast<double>(i)},
                           {"topics", {{"swarm/pose", {{"written", steps}, {"received", 2 * steps}}}}}};
  }
  launcher::RunOutcome summary() const { return launcher::build_summary(plan, referee, seen, reports, end); }

  launcher::LaunchPlan plan;
  field::World world;
  mission::Referee referee;
  launcher::Observed seen;
  launcher::Reports reports;
  launcher::Ending end;
};

const std::vector<Vec3> kNearTheSource = {{10.1, 10.0, 0.0}, {8.0, 9.0, 0.0}, {7.0, 7.0, 0.0}};

ChildExit exit_of(const std::string& name, int code, int signal, bool expected = false) {
  ChildExit e;
  e.name = name;
  e.pid = 4242;
  e.code = code;
  e.signal = signal;
  e.expected = expected;
  return e;
}

}  // namespace

TEST(Summary, AConvergedRunWhoseRecordLostNothingSucceeds) {
  JudgedRun r;
  r.field_ended("converged", 33, kNearTheSource);
  const auto out = r.summary();
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_TRUE(out.summary["converged"].get<bool>());
  EXPECT_EQ(out.summary["steps"], 33);
  EXPECT_NEAR(out.summary["final_distance"].get<double>(), 0.1, 1e-9);
  EXPECT_TRUE(out.summary["recording"]["complete"].get<bool>());
  EXPECT_EQ(out.summary["agents"][0]["mode"], "individual");
  EXPECT_EQ(out.summary["startup"]["rss_mb_per_agent_median"], 11.0);
}

TEST(Summary, ARunWhoseRecordLostDataIsNotASuccessEvenWhenItConverged) {
  JudgedRun r;
  r.field_ended("converged", 33, kNearTheSource);
  r.end.lost = {"the recorder (pid 4242) killed by signal 9 (SIGKILL): ..."};
  const auto out = r.summary();
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_TRUE(out.summary["converged"].get<bool>());  // (the mission's own verdict is kept)
  EXPECT_FALSE(out.summary["recording"]["complete"].get<bool>());
  EXPECT_EQ(out.summary["recording"]["lost"].size(), 1u);
}

TEST(Summary, SamplesMissingAtStartUpAreShownButDoNotFailAConvergedRun) {
  JudgedRun r;
  r.field_ended("converged", 33, kNearTheSource);
  r.reports.recorded = JudgedRun::recorded(false);
  const auto out = r.summary();
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_FALSE(out.summary["recording"]["recorded_everything"].get<bool>());
  EXPECT_EQ(out.summary["recording"]["missing"].size(), 1u);
}

TEST(Summary, ARunThatRanOutOfStepsDidNotConvergeAndFails) {
  JudgedRun r;
  r.field_ended("max_steps", 150, kNearTheSource);
  const auto out = r.summary();
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_FALSE(out.summary["converged"].get<bool>());
  EXPECT_EQ(out.summary["reason"], "max_steps");
}

TEST(Summary, ATrackingRunSucceedsByRunningItsCourseAndHasNoDistanceToASource) {
  JudgedRun r(scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/thesis-6.4.5-pair.yaml"));
  r.field_ended("max_steps", 150, {{1, 2, 0}, {3, 4, 0}});
  r.reports.recorded["tracking"] = {{"groups", json::array()}};
  const auto out = r.summary();
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_TRUE(out.summary["final_distance"].is_null());
  EXPECT_TRUE(out.summary["agents"][0]["distance_to_source"].is_null());
  EXPECT_EQ(out.summary["tracking"], r.reports.recorded["tracking"]);
}

TEST(Summary, AnInterruptedRunExits130WhateverTheFieldServiceSaid) {
  JudgedRun r;
  r.field_ended("converged", 33, kNearTheSource);
  r.end.interrupted = true;
  const auto out = r.summary();
  EXPECT_EQ(out.exit_code, 130);
  EXPECT_EQ(out.summary["reason"], "interrupted");
}

TEST(Summary, AnAbortOrNoAgentStartingIsTheReasonBeforeTheFieldServicesOwn) {
  JudgedRun r;
  r.field_ended("converged", 33, kNearTheSource);
  r.end.aborted = true;
  EXPECT_EQ(r.summary().summary["reason"], "aborted: an agent exited and the scenario says on_agent_exit: abort");
  EXPECT_EQ(r.summary().exit_code, 1);
  r.end.none_started = true;
  EXPECT_EQ(r.summary().summary["reason"], "aborted: every agent process exited before the world's first step");
}

TEST(Summary, WithoutAFieldReportTheObserversStopReasonDecidesElseTheFieldServiceFailed) {
  JudgedRun r;
  EXPECT_EQ(r.summary().summary["reason"], "field service failed");
  r.seen.stopped = true;
  r.seen.stop_reason = "converged";
  r.seen.step = 40;
  const auto out = r.summary();
  EXPECT_EQ(out.summary["reason"], "converged");
  EXPECT_EQ(out.summary["steps"], 40);
}

TEST(Summary, AnAgentWithoutAReportShowsWhatTheObserverSawOfIt) {
  JudgedRun r;
  r.field_ended("converged", 33, {{10.1, 10.0, 0.0}});
  msg::Pose p;
  p.agent_id = 1;
  p.position = Vec3(5, 6, 0);
  r.seen.poses[1] = p;
  r.end.pids = {{"agent-0", 100}, {"agent-1", 101}};
  const auto out = r.summary();
  const json& a1 = out.summary["agents"][1];
  EXPECT_EQ(a1["pid"], 101);
  EXPECT_EQ(a1["end"], "no report (the process did not finish cleanly)");
  EXPECT_EQ(a1["final_position"], json::array({5.0, 6.0, 0.0}));
  const json& a2 = out.summary["agents"][2];
  EXPECT_EQ(a2["pid"], 0);  // never started
  EXPECT_EQ(a2["mode"], "unknown");
  EXPECT_TRUE(a2["final_position"].is_null());
}

TEST(Summary, MessagesAndRejectedSamplesAreSummedOverEveryProcess) {
  JudgedRun r;
  r.field_ended("converged", 33, kNearTheSource);
  r.reports.field["rejected"] = json::array({{{"topic", "swarm/pose"}, {"count", 2}}});
  r.reports.agents[1]["rejected"] = json::array({{{"topic", "swarm/reading"}, {"count", 3}}});
  r.reports.agents[2]["topics"]["swarm/group/msg"] = {{"written", 5}, {"received", 7}};
  r.seen.launcher_rejections = json::array({{{"topic", "swarm/event"}, {"count", 1}}});
  const auto out = r.summary();
  EXPECT_EQ(out.summary["messages"]["sent"], 30 + 3 * 33 + 5);
  EXPECT_EQ(out.summary["messages"]["received"], 3 * 66 + 7);
  EXPECT_EQ(out.summary["messages"]["group_protocol"]["sent"], 5);
  EXPECT_EQ(out.summary["rejected"]["total"], 6);
  ASSERT_EQ(out.summary["rejected"]["by"].size(), 3u);
  EXPECT_EQ(out.summary["rejected"]["by"][0]["process"], "field_service");
  EXPECT_EQ(out.summary["rejected"]["by"][1]["process"], "agent-1");
  EXPECT_EQ(out.summary["rejected"]["by"][2]["process"], "launcher");
}

TEST(Summary, TheRecordedRunsInvariantCheckReplacesTheObserversLiveOne) {
  JudgedRun r;
  r.field_ended("converged", 33, kNearTheSource);
  r.seen.violations = {"live: two groups hold agent 1"};
  EXPECT_EQ(r.summary().summary["invariant_violations"], 1);
  EXPECT_EQ(r.summary().summary["violations"], json::array({"live: two groups hold agent 1"}));
  r.reports.recorded["invariant_violations"] = 0;
  EXPECT_EQ(r.summary().summary["invariant_violations"], 0);
  EXPECT_TRUE(r.summary().summary["violations"].empty());
}

TEST(Summary, AnAgentKilledByAnInjectedFaultIsNotAProcessFailure) {
  const scenario::Scenario sc = scenario::parse_scenario(kBowl, "bowl.yaml");
  EXPECT_FALSE(launcher::judge_exit(exit_of("agent-1", -1, 9), true, sc).failure);
  EXPECT_FALSE(launcher::judge_exit(exit_of("agent-1", 0, 0), false, sc).failure);
  const auto crashed = launcher::judge_exit(exit_of("agent-1", -1, 9), false, sc);
  EXPECT_TRUE(crashed.failure);
  EXPECT_FALSE(crashed.abort);  // (on_agent_exit: continue, the default)
  EXPECT_NE(crashed.what.find("agent-1 (pid 4242) killed by signal 9"), std::string::npos) << crashed.what;
}

TEST(Summary, AnAgentThatFailsAbortsTheRunOnlyWhenTheScenarioSaysAbortAndTheFieldServiceNever) {
  const scenario::Scenario sc = scenario::parse_scenario(std::string(kBowl) + "on_agent_exit: abort\n", "bowl.yaml");
  EXPECT_TRUE(launcher::judge_exit(exit_of("agent-0", 1, 0), false, sc).abort);
  EXPECT_FALSE(launcher::judge_exit(exit_of("agent-0", -1, 9), true, sc).abort);
  const auto field = launcher::judge_exit(exit_of("field_service", 1, 0), false, sc);
  EXPECT_TRUE(field.failure);
  EXPECT_FALSE(field.abort);
}

TEST(Summary, EachAgentCountsOnceByItsLastProcessAndAPackForEachOfItsAgents) {
  const JudgedRun r;
  // agent-1 was killed, then its restart finished; agent-2 was stopped by the launcher.
  const auto ends = launcher::agent_ends(
      {exit_of("agent-0", 0, 0), exit_of("agent-1", -1, 9), exit_of("agent-1", 0, 0), exit_of("agent-2", -1, 15, true),
       exit_of("field_service", 0, 0), exit_of("recorder", 1, 0)},
      r.plan);
  EXPECT_EQ(ends.finished, 2u);
  EXPECT_EQ(ends.stopped, 1u);
  EXPECT_EQ(ends.failed, 0u);
  const JudgedRun packed(
      scenario::parse_scenario(kBowl, "bowl.yaml", {scenario::parse_override("agents.per_process=2")}));
  const auto pack_ends = launcher::agent_ends({exit_of("pack-0", 1, 0), exit_of("pack-2", 0, 0)}, packed.plan);
  EXPECT_EQ(pack_ends.failed, 2u);
  EXPECT_EQ(pack_ends.finished, 1u);
}
