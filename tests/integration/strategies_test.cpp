// The strategies across processes: the switching strategy with its groups over real DDS gives
// the in-process trajectories, and a group survives the SIGKILL of the member computing its
// estimate with the filter's state intact; a tracking swarm (Sec. 6.4) and a 3D level-surface
// swarm (Sec. 7.4) give the in-process trajectories.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>

#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm_process.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

TEST(SwitchingOverDds, ProcessesGiveTheSameTrajectoriesSwitchesAndGroupAsTheInProcessSimulation) {
  // Sec. 6.3.3's trial: five agent processes, one asks for help at k = 8, a group of N_min = 3
  // forms through the decentralised protocol, the others stay individual.
  const std::string dir = fresh_dir("switching-determinism");
  Child c =
      Child::start({bin("swarm"), "run", "thesis-6.3.3-p0.90", "--json", "--quiet", "--out", dir}, dir + ".stdout");
  const int rc = c.wait(120s);
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << c.output();
  ASSERT_EQ(rc, 0) << s.dump(2);
  const sim::EpisodeResult sim = sim::run_episode(scenario::load_scenario_file(scenario_path("thesis-6.3.3-p0.90")));
  EXPECT_EQ(s["steps"].get<std::uint64_t>(), sim.steps);
  EXPECT_EQ(s["converged"].get<bool>(), sim.converged);
  for (std::size_t i = 0; i < sim.trajectories.size(); ++i)
    EXPECT_EQ(trajectory_difference(dir, i, sim.trajectories[i]), "");
  // The same switches (agent, step, direction) ...
  std::multiset<std::tuple<std::uint32_t, std::uint64_t, std::string, std::string>> dds_sw, sim_sw;
  for (const auto& w : s["switches"])
    dds_sw.emplace(w["agent"].get<std::uint32_t>(), w["step"].get<std::uint64_t>(), w["from"].get<std::string>(),
                   w["to"].get<std::string>());
  for (const auto& w : sim.switches) sim_sw.emplace(w.agent_id, w.step, msg::to_string(w.from), msg::to_string(w.to));
  EXPECT_EQ(dds_sw, sim_sw) << "over DDS: " << s["switches"].dump(1);
  // ... and one group of N_min = 3 with the same members.
  ASSERT_EQ(s["groups"].size(), 1u) << s["groups"].dump(2);
  EXPECT_EQ(s["groups"][0]["n_min"].get<std::uint32_t>(), 3u);
  std::vector<std::uint32_t> members = s["groups"][0]["members"].get<std::vector<std::uint32_t>>();
  for (const auto& g : sim.groups)
    if (g.kind == "committed") {
      std::vector<std::uint32_t> expect(g.members.begin(), g.members.end());
      std::sort(expect.begin(), expect.end());
      std::sort(members.begin(), members.end());
      EXPECT_EQ(members, expect);
    }
  EXPECT_EQ(s["invariant_violations"].get<int>(), 0);
  EXPECT_TRUE(processes_mentioning(dir).empty());
}

TEST(CooperativeOverDds, KillingTheEstimatorHandsItsFilterStateToAnotherMember) {
  // Four agents cooperate from the first step (Sec. 6.3.1's light field); at step 20 the launcher
  // kills the member computing the group's estimates (the fault target group_estimator) with
  // SIGKILL. Another member must take over from the last published estimate: the next estimate
  // comes from a different member, for a later step, with the covariance continuing (not
  // restarted from P0), and the group of three reaches the light. Everything is read from the
  // recorded run (run.db), whose recorder is matched before the first step, so no estimate can
  // be missed by a late observer.
  const std::string dir = fresh_dir("estimator-kill");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/coop.yaml";
  {
    std::ofstream f(file);
    f << "name: estimator-kill\nseed: 2\n"
         "field: {kind: light, source: [2.0, 0.8], scale: 0.5, max: 5000}\n"
         "noise: {kind: relative, percent: 3, distribution: gaussian}\n"
         "agents: {count: 4, region: {min: [-1.5, -1.5], max: [-1.0, -1.0]}, max_step: 0.3}\n"
         "strategy: {type: cooperative, step: 0.05, filter: kalman, Q: 1, W: 0.01, V: 0.01, P0: 1, radius: 0.2, coop_step: 0.05}\n"
         "clock: {mode: lockstep, dt: 0.1}\n"
         "stop: {max_steps: 400, distance_tolerance: 0.25, require: any}\non_agent_exit: continue\n"
         "faults:\n  - {kind: kill, step: 20, target: group_estimator}\n";
  }
  const std::string run = dir + "/run";
  Child c = Child::start({bin("swarm"), "run", file, "--json", "--quiet", "--out", run}, dir + "/out.txt");
  const int rc = c.wait(180s);
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << "exit " << rc << ": " << c.output();
  ASSERT_EQ(rc, 0) << s.dump(2);
  EXPECT_TRUE(s["converged"].get<bool>()) << s.dump(2);
  ASSERT_EQ(s["faults"].size(), 1u) << s["faults"].dump(2);
  ASSERT_EQ(s["faults"][0]["kind"], "fault_injected") << s["faults"].dump(2);
  const std::string process = s["faults"][0]["detail"]["process"].get<std::string>();
  ASSERT_EQ(process.rfind("agent-", 0), 0u) << process;
  const auto victim = static_cast<msg::AgentId>(std::stoul(process.substr(6)));

  recorder::RunDatabase rdb(recorder::resolve_run_db(run), recorder::RunDatabase::Mode::ReadOnly);
  struct Estimate {
    std::int64_t step;
    msg::AgentId estimator;
    std::int64_t group;
    double p00;  // the field value's variance, P(0, 0)
  };
  std::vector<Estimate> seen;
  {
    recorder::Query q(rdb.handle(),
                      "SELECT step, estimator_id, group_id, json_extract(covariance, '$[0]') FROM estimates "
                      "WHERE covariance IS NOT NULL AND json_array_length(covariance) > 0 ORDER BY step");
    while (q.next()) seen.push_back({q.i(0), static_cast<msg::AgentId>(q.i(1)), q.i(2), q.d(3)});
  }
  // The last estimate of the victim and the first of its successor.
  const Estimate* before = nullptr;
  const Estimate* after = nullptr;
  for (const auto& e : seen) {
    if (e.estimator == victim && (!before || e.step > before->step)) before = &e;
    if (e.estimator != victim && before && e.step > before->step && (!after || e.step < after->step)) after = &e;
  }
  ASSERT_NE(before, nullptr) << "the victim agent-" << victim << " published no estimate (" << seen.size()
                             << " recorded)";
  ASSERT_NE(after, nullptr) << "no other member published an estimate after the kill";
  EXPECT_GE(before->step, 15) << "the estimates flowed before the kill at step 20";
  EXPECT_EQ(after->group, before->group);
  // Continuity: the successor imported the victim's last published estimate (its event says
  // which), its first estimate is for a later step, and the field-value variance carries on at
  // the scale it had reached.
  // The group was every agent, from one request at step 0, whatever poses had arrived by then:
  // the request names every other agent, so it depends on no start-up timing. (Events come from
  // several writers, so their order in the recording is not the order they happened in.)
  {
    recorder::Query q(rdb.handle(),
                      "SELECT kind, detail FROM events WHERE kind IN ('help_requested', 'group_refused', "
                      "'group_committed')");
    std::vector<json> requests, commits;
    while (q.next()) {
      const std::string kind = q.s(0);
      (kind == "group_committed" ? commits : requests).push_back(json::parse(q.s(1)));
      if (kind == "group_refused") ADD_FAILURE() << "refused: " << requests.back().dump();
    }
    ASSERT_EQ(requests.size(), 1u) << json(requests).dump();
    EXPECT_EQ(requests[0]["step"], 0) << requests[0].dump();
    EXPECT_EQ(commits.size(), 4u) << json(commits).dump();
    for (const auto& c : commits) EXPECT_EQ(c["members"], json::array({0, 1, 2, 3})) << c.dump();
  }
  std::vector<json> takeovers;
  {
    recorder::Query q(rdb.handle(), "SELECT detail FROM events WHERE kind = 'estimator_takeover' ORDER BY recv_wall_s");
    while (q.next()) takeovers.push_back(json::parse(q.s(0)));
  }
  ASSERT_EQ(takeovers.size(), 1u);
  EXPECT_EQ(takeovers[0]["previous_estimator"].get<msg::AgentId>(), victim);
  EXPECT_EQ(takeovers[0]["agent"].get<msg::AgentId>(), after->estimator);
  // The successor continues from the newest estimate it received. The kill at step 20 lands while
  // the victim publishes its estimate of step 19, and a writer sends to each reader in turn over
  // unicast, so a SIGKILL in between can leave the recorder with that estimate and the successor
  // without it (seen in CI: 19 recorded, 18 imported). It is then the one before, never older:
  // every earlier estimate was sent a whole step before the kill.
  const std::int64_t from = takeovers[0]["from_step"].get<std::int64_t>();
  EXPECT_LE(from, before->step);
  EXPECT_GE(from, before->step - 1) << "the successor imported an old estimate";
  EXPECT_TRUE(
      std::any_of(seen.begin(), seen.end(), [&](const Estimate& e) { return e.estimator == victim && e.step == from; }))
      << "the successor imported step " << from << ", which the victim never published";
  EXPECT_LE(after->step, before->step + 15) << "the takeover took too many steps";
  EXPECT_LT(after->p00, 3.0 * before->p00 + 1e-9) << "the successor restarted the filter";
  EXPECT_TRUE(processes_mentioning(run).empty());
}

// `swarm run --json` of a shipped scenario with its `stop` line replaced by max_steps `steps`.
struct ShortRun {
  std::string file, run, output;
  int rc = -1;
  json summary;
};
ShortRun run_shortened(const std::string& scenario, const std::string& stop, int steps, const std::string& name) {
  ShortRun r;
  const std::string dir = fresh_dir(name);
  std::filesystem::create_directories(dir);
  r.file = dir + "/" + scenario + ".yaml";
  r.run = dir + "/run";
  std::ifstream in(scenario_path(scenario));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.find(stop) == std::string::npos) {
    r.output = scenario + " has no line '" + stop + "'";
    r.summary = json(json::value_t::discarded);  // the caller's first check fails and says why
    return r;
  }
  text.replace(text.find(stop), stop.size(), "stop: {max_steps: " + std::to_string(steps) + "}");
  std::ofstream(r.file) << text;
  Child c = Child::start({bin("swarm"), "run", r.file, "--json", "--quiet", "--out", r.run}, dir + "/out.txt");
  r.rc = c.wait(180s);
  r.output = c.output();
  r.summary = json::parse(r.output, nullptr, false);
  return r;
}

// A shortened run that succeeded (`succeeds` says what success means for it), and whose agents
// took the in-process simulation's trajectories exactly (x and y) over as many steps: the
// simulation, or nothing after a failure that says why.
std::optional<sim::EpisodeResult> ran_like_in_process(const ShortRun& r, const char* succeeds) {
  if (r.summary.is_discarded()) {
    ADD_FAILURE() << "exit " << r.rc << ": " << r.output;
    return std::nullopt;
  }
  if (r.rc != 0) {
    ADD_FAILURE() << succeeds << " (exit " << r.rc << "): " << r.summary.dump(2);
    return std::nullopt;
  }
  sim::EpisodeResult sim = sim::run_episode(scenario::load_scenario_file(r.file));
  EXPECT_EQ(r.summary["steps"].get<std::uint64_t>(), sim.steps);
  for (std::size_t i = 0; i < sim.trajectories.size(); ++i)
    EXPECT_EQ(trajectory_difference(r.run, i, sim.trajectories[i]), "");
  return sim;
}

TEST(TrackingOverDds, ProcessesTrackTheTargetLikeTheInProcessRunAndMergeThroughTheGroupFormationService) {
  // Sec. 6.4.5's switching trial (Fig. 32-34) over real DDS: the field service moves the target
  // and hands each agent process its noisy bearing; every agent steps the whole tracking team on
  // the bearings the others publish; the group-formation service commits the two pairs and then
  // merges them into one group of four (Alg. 6.4.1).
  // Lock-step: the same trajectories and merge step as the in-process simulation, and a
  // recording that `swarm report` draws.
  const ShortRun r = run_shortened("thesis-6.4.5-switching", "stop: {max_steps: 500}", 80, "tracking-determinism");
  const std::string& run = r.run;
  const json& s = r.summary;
  const auto in_process = ran_like_in_process(r, "a tracking run that runs its course succeeds");
  ASSERT_TRUE(in_process);
  const sim::EpisodeResult& sim = *in_process;
  // Every agent merged at the same step in process; the processes report that step.
  std::set<std::uint64_t> sim_merges;
  std::size_t merge_events = 0;
  for (const auto& e : sim.events)
    if (e.kind == "groups_merged") {
      ++merge_events;
      sim_merges.insert(json::parse(e.detail)["step"].get<std::uint64_t>());
    }
  ASSERT_EQ(sim_merges.size(), 1u) << "one merge, the same step in every agent";
  EXPECT_EQ(merge_events, 4u);
  const json& t = s["tracking"];
  ASSERT_TRUE(t.is_object()) << s.dump(2);
  EXPECT_EQ(t["merge_steps"].get<std::vector<std::uint64_t>>(),
            std::vector<std::uint64_t>(sim_merges.begin(), sim_merges.end()));
  ASSERT_EQ(t["groups_at_end"].size(), 1u);
  EXPECT_EQ(t["groups_at_end"][0]["members"].size(), 4u);
  EXPECT_LT(t["final_distance"].get<double>(), t["over_steps"][0]["distance"].get<double>()) << "the group closed in";
  // The recording holds the target's path (steps 0..80) and the groups' estimates; the report drew them.
  recorder::RunDatabase rdb(recorder::resolve_run_db(run), recorder::RunDatabase::Mode::ReadOnly);
  EXPECT_EQ(recorder::scalar(rdb.handle(), "SELECT count(DISTINCT step) FROM targets"), 81);
  EXPECT_GT(recorder::scalar(rdb.handle(), "SELECT count(*) FROM estimates WHERE filter = 'ekf'"), 79);
  // The group-formation service committed the two pairs, and then the merge into one group of
  // four at the step the agents merged their teams (its events, from the agent processes).
  EXPECT_EQ(recorder::scalar(
                rdb.handle(),
                "SELECT count(DISTINCT json_extract(detail, '$.members')) FROM events WHERE kind = 'group_committed'"),
            2);
  EXPECT_EQ(recorder::scalar(rdb.handle(), "SELECT count(*) FROM events WHERE kind = 'group_merged' AND step BETWEEN " +
                                               std::to_string(*sim_merges.begin()) + " AND " +
                                               std::to_string(*sim_merges.begin() + 1) +
                                               " AND json_array_length(json_extract(detail, '$.members')) = 4"),
            1);
  bool paths = false;
  for (const auto& p : s["pictures"]) paths |= p.get<std::string>().find("tracking_paths.png") != std::string::npos;
  EXPECT_TRUE(paths) << s["pictures"].dump();
  // Nothing of the mission is missing from the recording (the loss check's list is per topic).
  for (const auto& m : s["recording"]["missing"])
    for (const char* topic :
         {"swarm/target", "swarm/group/estimate", "swarm/measurement", "swarm/pose", "swarm/reading"})
      EXPECT_EQ(m.get<std::string>().find(topic), std::string::npos) << m;
  EXPECT_EQ(s["invariant_violations"].get<int>(), 0);
  EXPECT_TRUE(processes_mentioning(run).empty());
}

TEST(TrackingOverDds, TwoTargetsAreTrackedByTheirOwnPairsWhichMergePerTargetThroughTheService) {
  // tracking-two-targets over real DDS: eight agent processes, every reading with a bearing of
  // each target; the service commits four pairs and merges each target's two pairs at that
  // target's own step. Lock-step: the in-process trajectories exactly.
  const ShortRun r = run_shortened("tracking-two-targets", "stop: {max_steps: 500}", 60, "two-targets");
  const json& s = r.summary;
  const auto sim = ran_like_in_process(r, "a tracking run that runs its course succeeds");
  ASSERT_TRUE(sim);
  ASSERT_EQ(sim->trajectories.size(), 8u);
  const json& t = s["tracking"];
  ASSERT_TRUE(t.is_object()) << s.dump(2);
  EXPECT_EQ(t["merge_steps"].size(), 2u) << t.dump(2);
  ASSERT_EQ(t["groups_at_end"].size(), 2u) << t.dump(2);
  std::set<int> tracked;
  for (const auto& g : t["groups_at_end"]) {
    tracked.insert(g["target"].get<int>());
    EXPECT_EQ(g["members"].size(), 4u);
  }
  EXPECT_EQ(tracked, (std::set<int>{0, 1}));
  recorder::RunDatabase rdb(recorder::resolve_run_db(r.run), recorder::RunDatabase::Mode::ReadOnly);
  EXPECT_EQ(recorder::scalar(rdb.handle(), "SELECT count(*) FROM (SELECT DISTINCT target_id, step FROM targets)"),
            2 * 61);
  EXPECT_EQ(recorder::scalar(rdb.handle(),
                             "SELECT count(*) FROM events WHERE kind = 'group_merged' AND "
                             "json_array_length(json_extract(detail, '$.members')) = 4"),
            2)
      << "the service merged each target's pairs";
  EXPECT_EQ(s["invariant_violations"].get<int>(), 0);
  EXPECT_TRUE(processes_mentioning(r.run).empty());
}

TEST(SurfaceOverDds, ProcessesGiveTheInProcessTrajectoriesAndTheReportDrawsTheLevelSurfaceRun) {
  // Sec. 7.4's cylinder (Fig. 39, 41) over real DDS: six agent processes in the Fig. 38 layout,
  // each reading the 3D field where it stands, every one stepping the same surface team on the
  // others' readings. Lock-step: the in-process trajectories exactly, and a recording that
  // `swarm report` turns into the 3D mission's pictures and figures.
  const ShortRun r = run_shortened("thesis-7.4-cylinder", "stop: {max_steps: 2000}", 120, "surface-determinism");
  const std::string& run = r.run;
  const json& s = r.summary;
  const auto in_process = ran_like_in_process(r, "a level-surface run that runs its course succeeds");
  ASSERT_TRUE(in_process);
  const sim::EpisodeResult& sim = *in_process;
  ASSERT_EQ(sim.trajectories.size(), 6u);
  for (std::size_t i = 0; i < sim.trajectories.size(); ++i) {
    // 3D: the in-process z as well (ran_like_in_process compared x and y).
    const json rep = read_json(run + "/agent-" + std::to_string(i) + ".report.json");
    ASSERT_EQ(rep["trajectory"].size(), sim.trajectories[i].size());
    EXPECT_EQ(rep["trajectory"].back()[2].get<double>(), sim.trajectories[i].back().z());
  }
  const json& t = s["surface"];
  ASSERT_TRUE(t.is_object()) << s.dump(2);
  EXPECT_EQ(t["level"].get<double>(), 20.0);
  EXPECT_LT(t["level_error_median"].get<double>(), 2.0) << "the centre is near the level C = 20";
  recorder::RunDatabase rdb(recorder::resolve_run_db(run), recorder::RunDatabase::Mode::ReadOnly);
  EXPECT_EQ(recorder::scalar(rdb.handle(), "SELECT count(DISTINCT step) FROM estimates WHERE filter = 'surface'"), 120);
  bool views = false;
  for (const auto& p : s["pictures"]) views |= p.get<std::string>().find("surface_views.png") != std::string::npos;
  EXPECT_TRUE(views) << s["pictures"].dump();
  EXPECT_EQ(s["invariant_violations"].get<int>(), 0);
  EXPECT_TRUE(processes_mentioning(run).empty());
}
