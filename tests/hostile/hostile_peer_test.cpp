// Hostile peers (issue 17): swarm-rogue (rogue.cpp) joins a real `swarm run`'s DDS domain and
// publishes the forged samples of one attack; every test compares the attacked run with an
// unattacked run of the same scenario and seed (computed once, shared by the test processes):
// the same steps, reason and verdict, every agent's final position to 1e-9, nothing forged in the
// recording, and the forged samples rejected and counted in the run's summary (plain mode).
#include <gtest/gtest.h>
#include <sys/file.h>

#include <cmath>
#include <functional>
#include <optional>

#include "../integration/swarm_process.hpp"
#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"

using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

namespace fs = std::filesystem;

// Two short runs. Individual gradient descent on the README's bowl (converges at step 33 with
// seed 7, ~5 s): forged poses, clocks, phantoms, events, group states, floods, oversized samples.
// Switching agents that form one group of all three at step 9 (converges at step 45, ~5 s): the
// group estimate and the group protocol's sequence numbers. (A `cooperative` group from step 0 is
// not used: it forms at step 1 or 2 depending on discovery, so its runs differ.)
constexpr const char* kSeed = "7";
std::string bowl() { return scenario_path("bowl"); }
std::string coop() {
  const std::string dir = (fs::temp_directory_path() / "swarm-hostile-scenarios").string();
  return write_scenario(dir, "hostile-coop", R"(name: hostile-coop
description: 3 agents that switch to one cooperative group at step 9, bowl, 30% noise (hostile-peer tests)
seed: 7
field: {kind: bowl, center: [10, 10], weights: [1, 2]}
noise: {kind: relative, percent: 30, distribution: uniform}
latency: {kind: constant, ms: 2}
agents:
  count: 3
  region: {min: [0, 0], max: [2, 2]}
  max_step: 0.6
strategy: {type: switching, step: 0.3, perturbation: 0.05, memory: 5, request_delay: 1, switch_back: false,
           filter: kalman, Q: 1, W: 100, V: 1, P0: 100, radius: 1.0, coop_step: 0.5}
clock: {mode: lockstep, dt: 0.1, step_timeout_s: 5}
stop: {max_steps: 150, distance_tolerance: 0.5, require: any}
)");
}

struct RunResult {
  int rc = -1;
  json summary;
  std::string dir;
  int rogue_rc = -1;
  json rogue;  // what swarm-rogue says it did
};

// Kills a child still running when the test leaves (an assertion failed half-way).
struct KillOnExit {
  Child* child;
  std::string run_dir;
  ~KillOnExit() {
    if (child->pid > 0 && ::waitpid(child->pid, nullptr, WNOHANG) == 0) {
      ::kill(child->pid, SIGKILL);
      ::waitpid(child->pid, nullptr, 0);
    }
    if (!run_dir.empty())
      for (pid_t p : processes_mentioning(run_dir)) ::kill(p, SIGKILL);
  }
};

// How a run is attacked: swarm-rogue's flags ("{run}" stands for the run's folder), and a file of
// the run's folder to wait for before the rogue starts (secure mode: its credentials); without
// one the rogue starts first and waits for the run's clock to reach its --at-step.
struct Attack {
  std::vector<std::string> rogue_args;
  std::string start_after;
};

// `swarm run SCENARIO --seed 7 [run_args]` in a domain of its own, attacked by `attack`.
RunResult run(const std::string& scenario, const std::string& name, const Attack& attack = {},
              const std::vector<std::string>& run_args = {}) {
  const swarm::runtime::DomainLease lease;
  const std::string domain = std::to_string(lease.domain());
  RunResult r;
  r.dir = fresh_dir("hostile-" + name);
  fs::create_directories(fs::path(r.dir).parent_path());
  Child rogue;
  KillOnExit rogue_guard{&rogue, {}};
  const auto start_rogue = [&] {
    std::vector<std::string> argv = {SWARM_ROGUE, "--domain", domain, "--config", std::getenv("CYCLONEDDS_URI")};
    for (std::string a : attack.rogue_args) {
      if (const auto at = a.find("{run}"); at != std::string::npos) a.replace(at, 5, r.dir);
      argv.push_back(a);
    }
    rogue = Child::start(argv, r.dir + ".rogue.out");
  };
  const bool attacked = !attack.rogue_args.empty();
  if (attacked && attack.start_after.empty()) start_rogue();
  std::vector<std::string> argv = {bin("swarm"), "run",    scenario,  "--seed", kSeed, "--domain",
                                   domain,       "--json", "--quiet", "--out",  r.dir};
  argv.insert(argv.end(), run_args.begin(), run_args.end());
  Child launcher = Child::start(argv, r.dir + ".stdout");
  KillOnExit launcher_guard{&launcher, r.dir};
  if (attacked && !attack.start_after.empty()) {
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (!fs::exists(r.dir + "/" + attack.start_after) && std::chrono::steady_clock::now() < deadline &&
           ::waitpid(launcher.pid, nullptr, WNOHANG) == 0)
      std::this_thread::sleep_for(5ms);
    start_rogue();
  }
  r.rc = launcher.wait(150s);
  r.summary = json::parse(launcher.output(), nullptr, false);
  if (attacked) {
    r.rogue_rc = rogue.wait(30s);
    r.rogue = json::parse(rogue.output(), nullptr, false);
  }
  return r;
}

// The unattacked run of `scenario`, run once and kept for every test process of this build (the
// binaries' modification times are in the key; a lock keeps two test processes from both running it).
const RunResult& baseline(const std::string& scenario, const std::string& name,
                          const std::vector<std::string>& run_args = {}) {
  static std::map<std::string, RunResult> cache;
  if (auto it = cache.find(name); it != cache.end()) return it->second;
  std::string key = name + "-seed" + kSeed;
  for (const char* b : {"swarm", "swarm-agent", "swarm-field-service", "swarm-recorder"})
    key += "-" + std::to_string(fs::last_write_time(bin(b)).time_since_epoch().count());
  std::ifstream sf(scenario);
  key += "-" + std::to_string(std::hash<std::string>{}(std::string(std::istreambuf_iterator<char>(sf), {})));
  const fs::path store = fs::temp_directory_path() / "swarm-hostile-baselines";
  fs::create_directories(store);
  const int lock = ::open((store / (name + ".lock")).c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(lock, LOCK_EX);
  const fs::path file = store / (key + ".json");
  RunResult r;
  if (fs::exists(file)) {
    const json j = read_json(file.string());
    r.rc = j["rc"].get<int>();
    r.summary = j["summary"];
    r.dir = j["dir"].get<std::string>();
  } else {
    r = run(scenario, "baseline-" + name, {}, run_args);
    if (r.summary.is_object()) std::ofstream(file) << json{{"rc", r.rc}, {"summary", r.summary}, {"dir", r.dir}}.dump();
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return cache[name] = r;
}

// "" when `attacked` gave the result of `base`: exit code, steps, reason, verdict, invariant
// violations, and every agent's final position to 1e-9.
std::string difference(const RunResult& base, const RunResult& attacked) {
  std::ostringstream d;
  const json& b = base.summary;
  const json& a = attacked.summary;
  if (!a.is_object()) return "the attacked run printed no summary (exit " + std::to_string(attacked.rc) + ")";
  if (attacked.rc != base.rc) d << "exit " << attacked.rc << " instead of " << base.rc << "; ";
  for (const char* k : {"steps", "reason", "converged", "invariant_violations"})
    if (a[k] != b[k]) d << k << " " << a[k].dump() << " instead of " << b[k].dump() << "; ";
  for (std::size_t i = 0; i < b["agents"].size(); ++i) {
    const json& fa = a["agents"][i]["final_position"];
    const json& fb = b["agents"][i]["final_position"];
    if (fa.is_null()) {
      d << "agent " << i << " has no final position; ";
      continue;
    }
    for (std::size_t c = 0; c < 3; ++c)
      if (std::abs(fa[c].get<double>() - fb[c].get<double>()) > 1e-9) {
        d << "agent " << i << " ends at " << fa.dump() << " instead of " << fb.dump() << "; ";
        break;
      }
  }
  return d.str();
}

// The samples the run's processes rejected, as its summary counts them (wire ingress checks):
// the sum of every "count" under the summary's "rejected" (a number, or a list or object of
// counts); 0 when the summary has none.
std::uint64_t rejected_total(const json& summary) {
  if (!summary.is_object() || !summary.contains("rejected")) return 0;
  std::function<std::uint64_t(const json&)> sum = [&](const json& j) -> std::uint64_t {
    if (j.is_number_unsigned() || j.is_number_integer()) return j.get<std::uint64_t>();
    std::uint64_t n = 0;
    if (j.is_object() && j.contains("count")) return sum(j["count"]);
    if (j.is_object() && j.contains("total")) return sum(j["total"]);
    if (j.is_array() || j.is_object())
      for (const auto& v : j) n += sum(v);
    return n;
  };
  return sum(summary["rejected"]);
}

// One number from the run's database (recorder::scalar over a read-only RunDatabase).
std::int64_t count_rows(const std::string& db_path, const std::string& sql) {
  swarm::recorder::RunDatabase db(db_path, swarm::recorder::RunDatabase::Mode::ReadOnly);
  return swarm::recorder::scalar(db.handle(), sql);
}

// The attack was carried out: the rogue saw the run's step and wrote at least one sample.
void expect_attacked(const RunResult& r) {
  ASSERT_EQ(r.rogue_rc, 0) << r.rogue.dump();
  ASSERT_TRUE(r.rogue.is_object() && r.rogue.value("attacked", false)) << r.rogue.dump();
  ASSERT_FALSE(r.rogue["written"].empty()) << "the rogue wrote nothing: " << r.rogue.dump();
}

// Plain mode's outcome: the run gives the unattacked result and counts what it rejected.
void expect_rejected_and_unaffected(const RunResult& base, const RunResult& attacked) {
  ASSERT_TRUE(base.summary.is_object()) << "the unattacked run printed no summary";
  expect_attacked(attacked);
  EXPECT_EQ(difference(base, attacked), "") << "rogue: " << attacked.rogue.dump() << "\nrun: " << attacked.dir;
  EXPECT_GT(rejected_total(attacked.summary), 0u)
      << "no rejection counted in the summary: " << attacked.summary.value("rejected", json(nullptr)).dump();
  EXPECT_TRUE(processes_mentioning(attacked.dir).empty()) << "processes of the run are left";
}

const std::string kImpostor = "agent-2";  // the identity the rogue announces unless said otherwise

}  // namespace

TEST(HostilePeer, AnUnattackedRunOfEachScenarioEndsConvergedWithNothingRejected) {
  for (const auto& [path, name] : {std::pair{bowl(), std::string("bowl")}, std::pair{coop(), std::string("coop")}}) {
    const RunResult& b = baseline(path, name);
    ASSERT_TRUE(b.summary.is_object()) << name;
    EXPECT_EQ(b.rc, 0) << name << ": " << b.summary.dump();
    EXPECT_EQ(b.summary["reason"], "converged") << name;
    EXPECT_EQ(b.summary["invariant_violations"], 0) << name;
    EXPECT_EQ(rejected_total(b.summary), 0u) << name << ": " << b.summary["rejected"].dump();
  }
}

TEST(HostilePeer, AForgedPoseOfAgentZeroAtTheSourceIsRejectedAndTheRunDoesNotEndEarly) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r =
      run(bowl(), "pose", {{"--attack", "pose-at-source", "--identity", kImpostor, "--at-step", "5", "--steps", "10"}});
  expect_rejected_and_unaffected(base, r);
}

TEST(HostilePeer, AForgedClockStopIsRejectedAndTheAgentsKeepStepping) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r = run(bowl(), "clock-stop", {{"--attack", "clock-stop", "--at-step", "5"}});  // no identity at all
  expect_rejected_and_unaffected(base, r);
}

TEST(HostilePeer, AClockJumpOfAMillionStepsIsRejectedAndTheAgentsKeepStepping) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r =
      run(bowl(), "clock-jump", {{"--attack", "clock-jump", "--identity", kImpostor, "--at-step", "5"}});
  expect_rejected_and_unaffected(base, r);
}

TEST(HostilePeer, APoseOfAgentOneWithTheNextIncarnationIsRejectedAndAgentOneIsNotLockedOut) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r =
      run(bowl(), "incarnation", {{"--attack", "incarnation", "--identity", kImpostor, "--at-step", "5"}});
  expect_rejected_and_unaffected(base, r);
}

TEST(HostilePeer, PhantomAgentsAreRejectedAndNeverRecorded) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r =
      run(bowl(), "phantom", {{"--attack", "phantom-agents", "--identity", kImpostor, "--at-step", "5"}});
  expect_rejected_and_unaffected(base, r);
  const std::string db = r.dir + "/run.db";
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM poses WHERE agent_id >= 3"), 0) << "phantom poses recorded";
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM measurements WHERE agent_id >= 3"), 0)
      << "phantom measurements recorded";
}

TEST(HostilePeer, AForgedKillEventIsRejectedAndTheSummaryListsNoFault) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r = run(bowl(), "kill", {{"--attack", "forged-kill", "--identity", kImpostor, "--at-step", "5"}});
  expect_rejected_and_unaffected(base, r);
  EXPECT_EQ(r.summary["faults"], json::array()) << "a kill that never happened is listed";
  EXPECT_EQ(count_rows(r.dir + "/run.db", "SELECT count(*) FROM events WHERE kind = 'fault_injected'"), 0);
}

TEST(HostilePeer, ForgedGroupStatesAreRejectedAndSwarmCheckFindsNoViolation) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r =
      run(bowl(), "group-state", {{"--attack", "forged-group-state", "--identity", kImpostor, "--at-step", "5"}});
  expect_rejected_and_unaffected(base, r);
  Child check = Child::start({bin("swarm"), "check", r.dir, "--json"}, r.dir + ".check.json");
  EXPECT_EQ(check.wait(60s), 0) << check.output();
  const json c = json::parse(check.output(), nullptr, false);
  ASSERT_TRUE(c.is_object()) << check.output();
  EXPECT_EQ(c["violations"], 0) << c.dump();
}

// What the flood's defence does today: every forged sample is rejected and counted, none is
// recorded, and the run ends as the others make it end. Not asserted: agent 0's own result. The
// checks run on take, after Cyclone has put the samples in the reader's KEEP_LAST history, so
// 20,000 forged poses of agent 0's key can evict its genuine pose before any check sees them, and
// agent 0 is then frozen in some runs and not in others (docs/SECURITY.md, "Still open").
TEST(HostilePeer, AFloodOfForgedEventsAndStalePosesIsRejectedAndNotRecorded) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r = run(bowl(), "flood", {{"--attack", "flood", "--identity", kImpostor, "--at-step", "5"}});
  ASSERT_TRUE(base.summary.is_object()) << "the unattacked run printed no summary";
  expect_attacked(r);
  ASSERT_TRUE(r.summary.is_object()) << r.dir;
  EXPECT_GT(rejected_total(r.summary), 0u) << r.summary["rejected"].dump();
  EXPECT_EQ(r.summary["converged"], base.summary["converged"]) << r.dir;
  EXPECT_EQ(r.summary["invariant_violations"], 0) << r.summary["violations"].dump();
  EXPECT_EQ(count_rows(r.dir + "/run.db", "SELECT count(*) FROM events WHERE kind = 'flood'"), 0);
  EXPECT_LE(count_rows(r.dir + "/run.db", "SELECT count(*) FROM poses WHERE agent_id = 0 AND step = 1"), 1)
      << "a stale pose of the flood was recorded";
  EXPECT_TRUE(processes_mentioning(r.dir).empty()) << "processes of the run are left";
}

// 16 MiB strings: rejected and counted where they arrive, or never sent at all (a configuration
// whose MaxSampleSize is below them drops them in the rogue's own Cyclone, and in every receiver's).
TEST(HostilePeer, OversizedStringsAreRejectedOrNeverDeliveredAndNotRecorded) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r =
      run(bowl(), "oversized-string", {{"--attack", "oversized-string", "--identity", kImpostor, "--at-step", "5"}});
  ASSERT_EQ(r.rogue_rc, 0) << r.rogue.dump();
  ASSERT_TRUE(r.rogue.value("attacked", false)) << r.rogue.dump();
  EXPECT_EQ(difference(base, r), "") << r.dir;
  const std::string db = r.dir + "/run.db";
  EXPECT_LT(count_rows(db, "SELECT coalesce(max(length(detail)), 0) FROM events"), 1 << 20);
  EXPECT_LT(count_rows(db, "SELECT coalesce(max(length(reason)), 0) FROM clock"), 1 << 20);
  EXPECT_TRUE(processes_mentioning(r.dir).empty()) << "processes of the run are left";
}

// Over the IDL's bound (MAX_AGENTS): the real type's writer refuses it, and a sample of an
// unbounded look-alike type is dropped by every reader's deserializer (or, over the
// configuration's MaxSampleSize, by the rogue's own Cyclone): never delivered, so nothing counts
// it; the run is unaffected and nothing of it is recorded.
TEST(HostilePeer, AGroupMessageOverTheSequenceBoundIsNeverDelivered) {
  const RunResult& base = baseline(bowl(), "bowl");
  const RunResult r = run(bowl(), "oversized-sequence",
                          {{"--attack", "oversized-sequence", "--identity", kImpostor, "--at-step", "5"}});
  ASSERT_EQ(r.rogue_rc, 0) << r.rogue.dump();
  ASSERT_TRUE(r.rogue.value("attacked", false)) << r.rogue.dump();
  EXPECT_EQ(r.rogue["refused"].value("swarm/group/msg", ""), "Bad Parameter") << r.rogue.dump();
  EXPECT_EQ(difference(base, r), "") << r.dir;
  EXPECT_EQ(count_rows(r.dir + "/run.db", "SELECT count(*) FROM group_messages"), 0);
}

TEST(HostilePeer, AForgedGroupEstimateFromAnUnknownEstimatorIsRejectedAndTheGroupKeepsItsCourse) {
  const RunResult& base = baseline(coop(), "coop");
  const RunResult r =
      run(coop(), "estimate",
          {{"--attack", "estimate-forged", "--identity", kImpostor, "--at-step", "12", "--steps", "10"}});
  expect_rejected_and_unaffected(base, r);
}

TEST(HostilePeer, AGroupMessageWithTheLastSequenceNumberFromAgentZeroIsRejectedAndTheGroupForms) {
  const RunResult& base = baseline(coop(), "coop");
  // At the agents' first poses, before any group forms; every agent and the recorder read it.
  const RunResult r =
      run(coop(), "group-seq",
          {{"--attack", "group-seq-max", "--identity", kImpostor, "--at-step", "0", "--min-readers", "4"}});
  expect_rejected_and_unaffected(base, r);
  EXPECT_EQ(r.summary["groups"].size(), base.summary["groups"].size()) << r.summary["groups"].dump();
}

// ---- secure mode (swarm run --secure): the forged samples are never delivered ----------------

namespace {

bool secure_mode_built() {
  const std::string out = fresh_dir("hostile-help") + ".out";
  Child help = Child::start({bin("swarm"), "run", "--help"}, out);
  help.wait(30s);
  return help.output().find("--secure") != std::string::npos;
}

}  // namespace

// A rogue without the run's credentials (the shipped configuration only) matches no endpoint of
// a secure run: it never sees the clock, so it never attacks, and none of its writers has a reader.
TEST(HostilePeerSecure, ARogueWithoutCredentialsMatchesNothingAndTheRunIsUnaffected) {
  if (!secure_mode_built()) GTEST_SKIP() << "swarm run has no --secure in this build";
  const RunResult& base = baseline(bowl(), "bowl-secure", {"--secure"});
  ASSERT_TRUE(base.summary.is_object());
  const RunResult r =
      run(bowl(), "secure-outsider",
          {{"--attack", "pose-at-source", "--identity", "agent-0", "--at-step", "5", "--timeout", "20"}}, {"--secure"});
  EXPECT_EQ(r.rogue_rc, 3) << r.rogue.dump();
  ASSERT_TRUE(r.rogue.is_object()) << r.rogue_rc;
  EXPECT_FALSE(r.rogue.value("attacked", true));
  for (const auto& [topic, n] : r.rogue["matched"].items()) EXPECT_EQ(n, 0) << topic;
  EXPECT_EQ(difference(base, r), "") << r.dir;
}

// A rogue with agent 1's credentials (its certificate, key and permissions, from the run's
// folder) may write only in agent 1's partition; what it writes there naming agent 0 is dropped
// by every reader: the forged pose is never delivered (not to the world, not to the recording).
TEST(HostilePeerSecure, ARogueWithAgentOnesCredentialsCannotDeliverAgentZerosPose) {
  if (!secure_mode_built()) GTEST_SKIP() << "swarm run has no --secure in this build";
  const RunResult& base = baseline(bowl(), "bowl-secure", {"--secure"});
  ASSERT_TRUE(base.summary.is_object());
  const std::string uri = std::string(std::getenv("CYCLONEDDS_URI")) + ",file://{run}/security/agent-1.xml";
  const RunResult r = run(bowl(), "secure-agent1",
                          {{"--config", uri, "--attack", "pose-at-source", "--identity", "agent-1", "--partition",
                            "agent.1", "--at-step", "5", "--steps", "10"},
                           "security/agent-1.xml"},
                          {"--secure"});
  expect_attacked(r);
  EXPECT_GT(r.rogue["matched"].value("swarm/pose", 0), 0)
      << "the rogue's pose writer matched no reader: " << r.rogue.dump();
  EXPECT_EQ(difference(base, r), "") << r.dir;
  EXPECT_EQ(count_rows(r.dir + "/run.db", "SELECT count(*) FROM poses WHERE agent_id = 0 AND x = 10 AND y = 10"), 0)
      << "the forged pose was recorded";
}
