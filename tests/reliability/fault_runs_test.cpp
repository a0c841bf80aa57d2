// Reliability: the shipped fault scenarios (scenarios/fault-*.yaml) and live `swarm fault`
// commands, end to end over DDS. Each run must end with the mission completed, zero invariant
// violations (swarm check over the recorded run), every injected fault recorded as an event,
// and nothing of the run left running. Prints the time from each fault to recovery
// ([ measure ] lines, docs/FAULTS.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "../integration/swarm_process.hpp"
#include "recovery.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

struct SwarmRun {
  int rc = -1;
  json summary;
  std::string dir;
};

SwarmRun swarm_run(const std::string& scenario, const std::string& dir, std::chrono::seconds timeout = 180s) {
  SwarmRun r;
  r.dir = dir;
  Child c = Child::start({bin("swarm"), "run", scenario, "--json", "--quiet", "--out", dir}, dir + ".stdout");
  r.rc = c.wait(timeout);
  r.summary = json::parse(c.output(), nullptr, false);
  return r;
}

std::vector<std::string> swarm_processes_of(const std::string& dir) {
  std::vector<std::string> out;
  for (pid_t p : processes_mentioning(dir)) out.push_back(std::to_string(p) + ": " + cmdline(p));
  return out;
}

// The run converged with no violation, recorded every fault it fired, and left nothing running.
void expect_mission_completed(const SwarmRun& r) {
  ASSERT_FALSE(r.summary.is_discarded()) << "swarm run printed no JSON summary (exit " << r.rc << ")";
  EXPECT_EQ(r.rc, 0) << "reason: " << r.summary["reason"] << "\n" << r.summary["process_failures"].dump(2);
  EXPECT_TRUE(r.summary["converged"].get<bool>()) << r.summary["reason"];
  EXPECT_EQ(r.summary["invariant_violations"].get<int>(), 0) << r.summary["violations"].dump(2);
  EXPECT_TRUE(r.summary["process_failures"].empty()) << r.summary["process_failures"].dump(2);
  EXPECT_TRUE(swarm_processes_of(r.dir).empty()) << ::testing::PrintToString(swarm_processes_of(r.dir));
}

// Fault events in the summary: {kind (fault_injected, fault_ended, fault_not_injected), detail.fault}.
std::multiset<std::string> fault_events(const json& summary) {
  std::multiset<std::string> out;
  for (const auto& f : summary["faults"])
    out.insert(f["kind"].get<std::string>() + ":" + f["detail"].value("fault", ""));
  return out;
}

std::int64_t count(const std::string& dir, const std::string& sql) {
  recorder::RunDatabase db(recorder::resolve_run_db(dir), recorder::RunDatabase::Mode::ReadOnly);
  return recorder::scalar(db.handle(), sql);
}

}  // namespace

TEST(FaultRuns, KillingAGroupMemberMidCooperationLeavesTheGroupOfFourAndTheMissionCompletes) {
  const SwarmRun r = swarm_run("fault-kill-member", fresh_dir("fault-kill-member"));
  expect_mission_completed(r);
  EXPECT_EQ(fault_events(r.summary), std::multiset<std::string>{"fault_injected:kill"});
  ASSERT_EQ(r.summary["faults"].size(), 1u);
  const json& d = r.summary["faults"][0]["detail"];
  EXPECT_EQ(d["process"], "agent-4") << "the highest-id member of the group of five";
  EXPECT_GE(r.summary["faults"][0]["step"].get<int>(), 120);
  // In lock-step the protocol's lease counts in the world's steps, which wait for the dead agent:
  // it is removed when DDS reports its pose instance gone or, once the world has left it behind,
  // when the steps have run out its lease (docs/GROUP_FORMATION.md, "Time").
  const auto changes = group_changes(r.summary);
  EXPECT_TRUE(any_contains(changes, "member 4 lost") || any_contains(changes, "lease expired for [4]"))
      << r.summary["groups"].dump(2);
  // The group estimate goes on with the four others (agent 4 is no longer a target).
  EXPECT_GT(count(r.dir,
                  "SELECT count(*) FROM estimates WHERE step > 125 AND json_array_length(targets) = 4 AND NOT EXISTS "
                  "(SELECT 1 FROM json_each(targets) WHERE json_extract(value, '$.agent') = 4)"),
            0);
  const auto rec = recovery_of(r.dir);
  ASSERT_TRUE(rec);
  ASSERT_TRUE(rec->regroup_s && rec->estimate_s);
  EXPECT_LT(*rec->regroup_s, 8.0) << "the leader removes a dead member once DDS (5 s participant lease) or the world "
                                     "(clock.step_timeout_s 5 s, then a lease of steps) has left it behind";
  print_recovery("fault-kill-member", *rec);
}

TEST(FaultRuns, KillingTheEstimatorHandsTheFilterToTheNextMemberAndTheMissionCompletes) {
  const SwarmRun r = swarm_run("fault-kill-estimator", fresh_dir("fault-kill-estimator"));
  expect_mission_completed(r);
  EXPECT_EQ(fault_events(r.summary), std::multiset<std::string>{"fault_injected:kill"});
  ASSERT_FALSE(r.summary["faults"].empty());
  EXPECT_EQ(r.summary["faults"][0]["detail"]["process"], "agent-0") << "the lowest-id member computes the estimate";
  EXPECT_EQ(count(r.dir,
                  "SELECT count(*) FROM events WHERE kind = 'estimator_takeover' AND "
                  "json_extract(detail, '$.previous_estimator') = 0"),
            1)
      << "agent 1 continues agent 0's filter";
  EXPECT_GT(count(r.dir, "SELECT count(*) FROM estimates WHERE estimator_id = 1 AND step > 120"), 0);
  const auto rec = recovery_of(r.dir);
  ASSERT_TRUE(rec && rec->regroup_s && rec->estimate_s);
  print_recovery("fault-kill-estimator", *rec);
}

TEST(FaultRuns, PausingTheFieldServiceForTwoSecondsHoldsTheWorldAndKeepsTheGroup) {
  const SwarmRun r = swarm_run("fault-pause-field", fresh_dir("fault-pause-field"));
  expect_mission_completed(r);
  EXPECT_EQ(fault_events(r.summary), (std::multiset<std::string>{"fault_injected:pause", "fault_ended:resume"}));
  const auto rec = recovery_of(r.dir);
  ASSERT_TRUE(rec && rec->end_at_s);
  EXPECT_NEAR(*rec->end_at_s - rec->at_s, 2.0, 0.5) << "SIGCONT 2 s after SIGSTOP";
  EXPECT_GE(rec->stall_s, 1.5) << "no world step while the field service is stopped";
  // The group of five is untouched: one group, formed once, no member lost.
  ASSERT_EQ(r.summary["groups"].size(), 1u) << r.summary["groups"].dump(2);
  EXPECT_EQ(r.summary["groups"][0]["members"].size(), 5u) << r.summary["groups"].dump(2);
  EXPECT_FALSE(any_contains(group_changes(r.summary), "lease expired")) << r.summary["groups"].dump(2);
  EXPECT_EQ(count(r.dir, "SELECT count(*) FROM events WHERE kind IN ('agent_lost', 'agent_timeout', 'step_forced')"),
            0);
  print_recovery("fault-pause-field", *rec);
}

TEST(FaultRuns, DroppingAFifthOfTheReadingsForOneHundredStepsDropsThemOnlyInTheWindow) {
  const SwarmRun r = swarm_run("fault-drop-readings", fresh_dir("fault-drop-readings"));
  expect_mission_completed(r);
  EXPECT_EQ(fault_events(r.summary), (std::multiset<std::string>{"fault_injected:drop", "fault_ended:window_end"}));
  // Lock-step delivers a dropped reading as a marker (readings.dropped = 1).
  const double in_window = count(r.dir, "SELECT count(*) FROM readings WHERE step BETWEEN 100 AND 199");
  const double dropped = count(r.dir, "SELECT count(*) FROM readings WHERE dropped = 1 AND step BETWEEN 100 AND 199");
  ASSERT_GT(in_window, 400);
  EXPECT_NEAR(dropped / in_window, 0.2, 0.06) << dropped << " of " << in_window;
  EXPECT_EQ(count(r.dir, "SELECT count(*) FROM readings WHERE dropped = 1 AND (step < 100 OR step > 199)"), 0);
  // The group holds through the missing readings and stays formed.
  EXPECT_FALSE(any_contains(group_changes(r.summary), "lease expired")) << r.summary["groups"].dump(2);
  std::printf(
      "[ measure ] fault-drop-readings: %.0f of %.0f readings dropped in steps 100-199 (%.1f%%), "
      "converged after %d steps\n",
      dropped, in_window, 100 * dropped / in_window, r.summary["steps"].get<int>());
}

TEST(FaultRuns, APartitionSplitsTheGroupForFiftyStepsAndTheMissionCompletesAfterTheHeal) {
  const SwarmRun r = swarm_run("fault-partition", fresh_dir("fault-partition"));
  expect_mission_completed(r);
  EXPECT_EQ(fault_events(r.summary),
            (std::multiset<std::string>{"fault_injected:partition", "fault_ended:window_end"}));
  // Each side stops counting the other: {2, 3, 4} goes on as a group of three during the window.
  EXPECT_GT(count(r.dir, "SELECT count(*) FROM group_states WHERE members = '[2,3,4]' AND step BETWEEN 120 AND 169"), 0)
      << r.summary["groups"].dump(2);
  // No cooperation traffic crossed the cut during the window: the {2,3,4} side's estimates
  // name none of agents 0, 1 as a target after the split settled.
  EXPECT_EQ(count(r.dir,
                  "SELECT count(*) FROM estimates WHERE step BETWEEN 125 AND 169 AND estimator_id >= 2 AND "
                  "EXISTS (SELECT 1 FROM json_each(targets) WHERE json_extract(value, '$.agent') IN (0, 1))"),
            0);
  const auto rec = recovery_of(r.dir);
  ASSERT_TRUE(rec && rec->regroup_s);
  print_recovery("fault-partition", *rec);
}

namespace {
// The fault-* setting without its planned fault (a copy of fault-kill-member minus `faults:`).
std::string live_scenario(const std::string& dir) {
  std::ifstream in(scenario_path("fault-kill-member"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = text.substr(0, text.find("\nfaults:")) + "\n";
  const auto name = text.find("name: fault-kill-member");
  text.replace(name, std::string("name: fault-kill-member").size(), "name: live-faults");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/live-faults.yaml";
  std::ofstream(file) << text;
  return file;
}

struct FaultCommand {
  int rc = -1;
  json reply;
};

FaultCommand swarm_fault(const std::string& run_dir, std::vector<std::string> args, const std::string& out) {
  std::vector<std::string> argv = {bin("swarm"), "fault", run_dir};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back("--json");
  Child c = Child::start(argv, out);
  FaultCommand f;
  f.rc = c.wait(60s);
  f.reply = json::parse(c.output(), nullptr, false);
  return f;
}
}  // namespace

TEST(FaultRuns, LiveFaultCommandsPauseRestartSkewAndDelayARunningSwarmAndAreRecorded) {
  const std::string dir = fresh_dir("fault-live");
  const std::string run_dir = dir + "/run";
  Child c =
      Child::start({bin("swarm"), "run", live_scenario(dir), "--json", "--quiet", "--out", run_dir}, dir + "/run.json");
  for (int i = 0; i < 1000 && !std::filesystem::exists(run_dir + "/control/launcher.json"); ++i)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(std::filesystem::exists(run_dir + "/control/launcher.json")) << "the launcher takes no commands";

  const FaultCommand pause = swarm_fault(run_dir, {"pause", "agent-3", "--for", "1"}, dir + "/pause.json");
  EXPECT_EQ(pause.rc, 0) << pause.reply.dump(2);
  const FaultCommand skew = swarm_fault(run_dir, {"skew", "agent-1", "--offset", "0.04"}, dir + "/skew.json");
  EXPECT_EQ(skew.rc, 0) << skew.reply.dump(2);
  // Waits for the group (k = 86) and restarts its highest-id member.
  const FaultCommand restart =
      swarm_fault(run_dir, {"restart", "group_member", "--after", "0.5"}, dir + "/restart.json");
  EXPECT_EQ(restart.rc, 0) << restart.reply.dump(2);
  EXPECT_EQ(restart.reply.value("process", ""), "agent-4");
  const FaultCommand delay =
      swarm_fault(run_dir, {"delay", "--topic", "group/estimate", "--ms", "30", "--steps", "20"}, dir + "/delay.json");
  EXPECT_EQ(delay.rc, 0) << delay.reply.dump(2);
  const FaultCommand bad = swarm_fault(run_dir, {"kill", "agent-9"}, dir + "/bad.json");
  EXPECT_EQ(bad.rc, 2) << "the run has agents 0..4";

  SwarmRun r;
  r.dir = run_dir;
  r.rc = c.wait(180s);
  r.summary = json::parse(c.output(), nullptr, false);
  expect_mission_completed(r);
  EXPECT_EQ(fault_events(r.summary),
            (std::multiset<std::string>{"fault_injected:pause", "fault_ended:resume", "fault_injected:skew",
                                        "fault_injected:restart", "fault_ended:start", "fault_injected:delay",
                                        "fault_ended:window_end"}))
      << r.summary["faults"].dump(2);
  for (const auto& f : r.summary["faults"]) EXPECT_EQ(f["detail"]["origin"], "live") << f.dump();
  // The restarted agent is a new incarnation that the world counts again.
  EXPECT_GT(count(run_dir, "SELECT count(*) FROM poses WHERE agent_id = 4 AND incarnation = 1"), 0);
  // ... and resumes where the process died (a process restart, not a new robot at the start):
  // its first pose is within one step (max_step 0.6) of the last one of incarnation 0, far from
  // the scenario's start region ([-16, -14]^2, about 10 away by then).
  {
    recorder::RunDatabase db(recorder::resolve_run_db(run_dir), recorder::RunDatabase::Mode::ReadOnly);
    recorder::Query q(db.handle(),
                      "SELECT (SELECT x FROM poses WHERE agent_id = 4 AND incarnation = 0 ORDER BY step DESC LIMIT 1),"
                      " (SELECT y FROM poses WHERE agent_id = 4 AND incarnation = 0 ORDER BY step DESC LIMIT 1),"
                      " (SELECT x FROM poses WHERE agent_id = 4 AND incarnation = 1 ORDER BY step LIMIT 1),"
                      " (SELECT y FROM poses WHERE agent_id = 4 AND incarnation = 1 ORDER BY step LIMIT 1)");
    ASSERT_TRUE(q.next());
    EXPECT_LT(std::hypot(q.d(2) - q.d(0), q.d(3) - q.d(1)), 0.6 + 1e-9)
        << "incarnation 1 starts at (" << q.d(2) << ", " << q.d(3) << "), incarnation 0 ended at (" << q.d(0) << ", "
        << q.d(1) << ")";
  }
  EXPECT_TRUE(std::filesystem::exists(run_dir + "/agent-4.report.json")) << "the new incarnation ended cleanly";
  EXPECT_FALSE(std::filesystem::exists(run_dir + "/control/launcher.json")) << "no live run after the end";
  for (int i = 0; i < 5; ++i) {
    const auto rec = recovery_of(run_dir, i);
    if (rec) print_recovery("live", *rec);
  }
}
