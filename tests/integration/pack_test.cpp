// Pack mode (`swarm run --agents-per-process K`, docs/ARCHITECTURE.md "Pack mode"): K agents in
// one process, on one DDS participant, seen by the rest of the run as K agents of their own.
#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm_process.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {
struct Outcome {
  int rc = -1;
  json summary;
  std::string dir;
};

Outcome swarm_run(const std::string& scenario, const std::string& dir, const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {bin("swarm"), "run", scenario, "--json", "--quiet", "--out", dir};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Child c = Child::start(argv, dir + ".stdout");
  Outcome r;
  r.dir = dir;
  r.rc = c.wait(240s);
  r.summary = json::parse(c.output(), nullptr, false);
  if (r.summary.is_discarded()) ADD_FAILURE() << "exit " << r.rc << ", stdout is not one JSON object:\n" << c.output();
  return r;
}

// (agent, incarnation, step) -> (x, y) of every recorded pose.
using Poses = std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, std::pair<double, double>>;
Poses recorded_poses(const std::string& run_dir) {
  recorder::RunDatabase db(recorder::resolve_run_db(run_dir), recorder::RunDatabase::Mode::ReadOnly);
  recorder::Query q(db.handle(), "SELECT agent_id, incarnation, step, x, y FROM poses");
  Poses out;
  while (q.next()) out[{q.i(0), q.i(1), q.i(2)}] = {q.d(3), q.d(4)};
  return out;
}

std::int64_t count(const std::string& run_dir, const std::string& sql) {
  recorder::RunDatabase db(recorder::resolve_run_db(run_dir), recorder::RunDatabase::Mode::ReadOnly);
  recorder::Query q(db.handle(), sql);
  return q.next() ? q.i(0) : -1;
}

std::int64_t last_pose_step(const std::string& run_dir, int agent) {
  return count(run_dir, "SELECT max(step) FROM poses WHERE agent_id = " + std::to_string(agent));
}

// A gradient run of `agents` agents, two a process, to max_steps (its tolerance is never met),
// with `faults` (YAML list items); the run's folder is DIR/run.
Outcome packed_fault_run(const std::string& dir, int agents, int max_steps, const std::string& clock,
                         const std::string& faults) {
  const std::string file =
      write_scenario(dir, "faults",
                     "name: pack-faults\nseed: 3\nfield: {kind: bowl}\nnoise: {kind: relative, percent: 1}\n"
                     "agents: {count: " +
                         std::to_string(agents) +
                         ", region: {min: [-6, -6], max: [-5, -5]}, max_step: 0.3, per_process: 2}\n"
                         "strategy: {type: gradient, step: 0.05}\nclock: " +
                         clock + "\nstop: {max_steps: " + std::to_string(max_steps) +
                         ", distance_tolerance: 0.01}\non_agent_exit: continue\nfaults:\n" + faults);
  return swarm_run(file, dir + "/run", {});
}

// Six agents whose readings have noise, latency and drops, each from (seed, agent, step): a
// packed agent given another agent's reading, or missing one, leaves the trajectories. (A
// cooperative run would say more, but its step-0 request for help races with discovery under
// load, packed or not: three unpacked runs of one seed of a 6-agent cooperative scenario ended
// 3.1, 4.2 and 4.3 from the source at load average 6-10; docs/ARCHITECTURE.md "Pack mode".)
const char* kSix =
    "name: pack-six\nseed: 4\n"
    "field: {kind: bowl, center: [10, 10], weights: [1, 2]}\n"
    "noise: {kind: relative, percent: 5}\n"
    "latency: {kind: lognormal, median_ms: 2, sigma: 0.5, cap_ms: 20, steps: 1, drop: 0.05}\n"
    "agents: {count: 6, region: {min: [-6, -6], max: [-5, -5]}, max_step: 0.3}\n"
    "strategy: {type: gradient, step: 0.2, perturbation: 0.05}\n"
    "clock: {mode: lockstep, dt: 0.1}\n"
    "stop: {max_steps: 120, distance_tolerance: 0.25, require: any}\n";
}  // namespace

TEST(PackMode, ThreeAgentsPerProcessRecordTheSamePosesAsOneProcessPerAgent) {
  const std::string dir = fresh_dir("pack-lockstep");
  const std::string file = write_scenario(dir, "six", kSix);
  const Outcome one = swarm_run(file, dir + "/k1", {"--seed", "4"});
  const Outcome packed = swarm_run(file, dir + "/k3", {"--seed", "4", "--agents-per-process", "3"});
  ASSERT_FALSE(one.summary.is_discarded());
  ASSERT_FALSE(packed.summary.is_discarded());
  EXPECT_EQ(packed.rc, one.rc) << packed.summary.dump(2);
  EXPECT_EQ(packed.summary["processes"]["agent_processes"], 2) << packed.summary["processes"].dump();
  EXPECT_EQ(packed.summary["processes"]["agents_per_process"], 3);
  EXPECT_EQ(one.summary["processes"]["agent_processes"], 6);
  EXPECT_TRUE(packed.summary["recording"]["complete"].get<bool>()) << packed.summary["recording"].dump(2);
  EXPECT_TRUE(packed.summary["process_failures"].empty()) << packed.summary["process_failures"].dump(2);
  EXPECT_EQ(packed.summary["steps"], one.summary["steps"]);
  // Both packs ran their agents; each agent wrote its own report.
  for (int i = 0; i < 6; ++i) {
    const json rep = read_json(packed.dir + "/agent-" + std::to_string(i) + ".report.json");
    ASSERT_TRUE(rep.is_object()) << "agent " << i;
    EXPECT_EQ(rep["agents_in_process"], 3);
  }
  const Poses a = recorded_poses(one.dir), b = recorded_poses(packed.dir);
  ASSERT_GT(a.size(), 6u * 10u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [key, xy] : a) {
    const auto it = b.find(key);
    ASSERT_NE(it, b.end()) << "agent " << std::get<0>(key) << " step " << std::get<2>(key) << " missing when packed";
    ASSERT_EQ(it->second, xy) << "agent " << std::get<0>(key) << " leaves the unpacked trajectory at step "
                              << std::get<2>(key);
  }
  EXPECT_TRUE(processes_mentioning(dir).empty());
}

TEST(PackMode, KillingOneAgentOfAPackStopsOnlyThatAgentAndKillProcessStopsTheWholePack) {
  const std::string dir = fresh_dir("pack-kill");
  const Outcome r = packed_fault_run(dir, 6, 80, "{mode: lockstep, dt: 0.1}",
                                     "  - {kind: kill, step: 10, target: agent-1}\n"
                                     "  - {kind: kill-process, step: 20, target: agent-5}\n");
  ASSERT_FALSE(r.summary.is_discarded());
  EXPECT_EQ(r.summary["processes"]["agent_processes"], 3);
  EXPECT_EQ(r.summary["steps"], 80) << r.summary.dump(2);
  // Neither fault is a failure of the run: the kill stopped one agent's logic (its pack went on
  // and exited 0), kill-process was an injected SIGKILL.
  EXPECT_TRUE(r.summary["process_failures"].empty()) << r.summary["process_failures"].dump(2);
  ASSERT_EQ(r.summary["faults"].size(), 2u) << r.summary["faults"].dump(2);
  EXPECT_EQ(r.summary["faults"][0]["detail"]["pack"], "pack-0") << r.summary["faults"].dump(2);
  EXPECT_EQ(r.summary["faults"][1]["detail"]["killed_process"], "pack-4") << r.summary["faults"].dump(2);
  const auto last_step = [&](int agent) { return last_pose_step(r.dir, agent); };
  // Agent 1 stopped at the kill (its pack sees the halt within a few milliseconds, a few steps at
  // this rate: 16 in one run); agent 0, in its pack, and agents 2 and 3 went on to the end.
  EXPECT_LT(last_step(1), 40);
  for (int a : {0, 2, 3}) EXPECT_EQ(last_step(a), 80) << "agent " << a;
  // Agents 4 and 5, the pack that kill-process hit, stopped there together.
  for (int a : {4, 5}) EXPECT_LE(last_step(a), 21) << "agent " << a;
  EXPECT_FALSE(std::filesystem::exists(r.dir + "/agent-1.report.json")) << "a killed agent writes no report";
  EXPECT_TRUE(std::filesystem::exists(r.dir + "/agent-0.report.json"));
  EXPECT_TRUE(processes_mentioning(dir).empty());
}

// A paused agent of a pack takes nothing and does nothing until it runs again, also where its
// inputs arrive: its step's reading and clock are taken in the thread that delivered them (a
// DataListener, docs/ARCHITECTURE.md "The critical path"), which must not act for it either.
// Agent 1 is paused at step 10 and not resumed before the world's stop: the world goes on
// without it after clock.step_timeout_s, its pack neighbour (agent 0) to the end.
TEST(PackMode, APausedAgentOfAPackPosesNothingWhileItsNeighbourGoesOn) {
  const std::string dir = fresh_dir("pack-pause");
  const Outcome r = packed_fault_run(dir, 4, 150, "{mode: lockstep, dt: 0.1, step_timeout_s: 1}",
                                     "  - {kind: pause, step: 10, target: agent-1}\n");
  ASSERT_FALSE(r.summary.is_discarded());
  EXPECT_EQ(r.summary["processes"]["agent_processes"], 2);
  EXPECT_EQ(r.summary["steps"], 150) << r.summary.dump(2);
  ASSERT_GE(r.summary["faults"].size(), 1u) << r.summary["faults"].dump(2);
  EXPECT_EQ(r.summary["faults"][0]["detail"]["pack"], "pack-0") << r.summary["faults"].dump(2);
  const auto last_step = [&](int agent) { return last_pose_step(r.dir, agent); };
  // The pack sees the halt within a few milliseconds (a few steps at this rate, as for a kill);
  // an agent that went on acting from its listener would pose to the last step.
  EXPECT_LT(last_step(1), 60);
  for (int a : {0, 2, 3}) EXPECT_EQ(last_step(a), 150) << "agent " << a;
  EXPECT_TRUE(processes_mentioning(dir).empty());
}
