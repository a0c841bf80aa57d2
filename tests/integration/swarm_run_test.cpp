// `swarm run` end to end: a field service and agent processes over Cyclone DDS on loopback.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "swarm/core/quantile.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/field/world.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm_process.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// A participant's options in the leased domain `d` (the rest as default).
dds::ParticipantOptions on_domain(const runtime::DomainLease& d) {
  dds::ParticipantOptions o;
  o.domain = static_cast<dds_domainid_t>(d.domain());
  return o;
}

// What the tests that start swarm's processes by hand share: a fresh folder, a domain of their
// own, the flags every process gets (scenario, agents, run folder, domain) and the test's own
// participant in that domain, with a pose and a clock reader.
struct ProcessBed {
  ProcessBed(const std::string& name, const std::string& scenario, int agents)
      : dir(fresh_dir(name)), participant(on_domain(domain)), poses(participant), clock(participant) {
    std::filesystem::create_directories(dir);
    common = {"--scenario", scenario, "--run-dir", dir, "--domain", std::to_string(domain.domain())};
    if (agents > 0) common.insert(common.end(), {"--agents", std::to_string(agents)});
  }
  // `argv` with the common flags after it.
  std::vector<std::string> with(std::vector<std::string> argv) const {
    argv.insert(argv.end(), common.begin(), common.end());
    return argv;
  }
  std::string dir;
  runtime::DomainLease domain;
  dds::Participant participant;
  dds::Reader<msg::Pose> poses;
  dds::Reader<msg::Clock> clock;
  std::vector<std::string> common;
};

// Stops (SIGCONT, then SIGTERM) and reaps the children that were started, at the end of a test.
struct StopOnExit {
  std::vector<Child*> children;
  ~StopOnExit() {
    for (Child* c : children)
      if (c->pid > 0) {
        ::kill(c->pid, SIGCONT);
        ::kill(c->pid, SIGTERM);
        c->wait(10s);
      }
  }
};

struct Observed {
  std::vector<msg::Reading> readings;
};

// Runs `swarm run` while listening to every reading over DDS from this test process.
json run_and_listen(const std::vector<std::string>& args, const std::string& dir, Observed* seen, int* rc) {
  // Listen in the run's own DDS domain: lease one and hand it to swarm run.
  const runtime::DomainLease domain;
  dds::Participant p(on_domain(domain));
  dds::Reader<msg::Reading> readings(p, dds::kAllAgentsPartition);
  std::vector<std::string> argv = {bin("swarm"), "run"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back("--domain");
  argv.push_back(std::to_string(domain.domain()));
  for (const char* a : {"--json", "--quiet", "--out"}) argv.push_back(a);
  argv.push_back(dir);
  std::filesystem::create_directories(dir);
  Child c = Child::start(argv, dir + ".stdout");
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  for (;;) {
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      ADD_FAILURE() << "swarm run did not finish in 120 s";
      break;
    }
    for (auto& s : readings.take())
      if (s.valid && seen) seen->readings.push_back(s.data);
    std::this_thread::sleep_for(5ms);
  }
  for (auto& s : readings.take())
    if (s.valid && seen) seen->readings.push_back(s.data);
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  const std::string out = c.output();
  json j = json::parse(out, nullptr, false);
  if (j.is_discarded()) ADD_FAILURE() << "stdout is not one JSON object:\n" << out;
  return j;
}

// Waits until each of agents 0..n-1 has published a pose of step >= `step` (the run is under way).
bool wait_for_steps(dds::Reader<msg::Pose>& poses, std::uint32_t n, msg::Step step, std::chrono::seconds timeout) {
  std::map<msg::AgentId, msg::Step> last;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    for (const auto& s : poses.take())
      if (s.valid && s.data.agent_id < n) last[s.data.agent_id] = std::max(last[s.data.agent_id], s.data.step);
    if (last.size() == n && std::all_of(last.begin(), last.end(), [&](const auto& kv) { return kv.second >= step; }))
      return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

// Waits until agent `id` is up (the reader has its start pose) and the world has published a
// clock sample after that (the world's clock goes out at least once a second while it waits for
// its agents, so the agent, which was up first, has heard the world by then).
bool wait_for_agent_and_clock(dds::Reader<msg::Pose>& poses, dds::Reader<msg::Clock>& clock, msg::AgentId id,
                              std::chrono::seconds timeout) {
  bool agent_up = false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    for (const auto& s : poses.take()) agent_up = agent_up || (s.valid && s.data.agent_id == id);
    bool clocked = false;
    for (const auto& s : clock.take()) clocked = clocked || s.valid;
    if (agent_up && clocked) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

// Waits until the world has published its clock `n` more times (a waiting world repeats it once
// a second, so that agents can tell a waiting world from a dead one).
bool wait_for_clock_repeats(dds::Reader<msg::Clock>& clock, int n, std::chrono::seconds timeout) {
  int seen = 0;
  (void)clock.take();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    for (const auto& s : clock.take()) seen += s.valid ? 1 : 0;
    if (seen >= n) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

// How often the main thread of `pid` has given up the CPU of its own accord (-1: no such process).
long voluntary_switches(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("voluntary_ctxt_switches:", 0) == 0) return std::stol(line.substr(line.find(':') + 1));
  return -1;
}

// Waits until the main thread of `pid` has woken and slept again twice: a loop that waits at most
// 25 ms at a time has then run since this call.
bool wait_until_it_ran(pid_t pid, std::chrono::seconds timeout) {
  const long before = voluntary_switches(pid);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (before >= 0 && std::chrono::steady_clock::now() < deadline) {
    if (voluntary_switches(pid) >= before + 2) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

}  // namespace

TEST(SwarmRun, BowlDemoReachesTheSourceWithFourProcessesAndLeavesNothingRunning) {
  const std::string dir = fresh_dir("bowl");
  Observed seen;
  int rc = -1;
  const json s = run_and_listen({"bowl"}, dir, &seen, &rc);
  ASSERT_EQ(rc, 0) << s.dump(2);
  EXPECT_TRUE(s["converged"].get<bool>());
  EXPECT_LT(s["final_distance"].get<double>(), 0.5);
  EXPECT_EQ(s["invariant_violations"].get<int>(), 0);
  for (const char* key : {"scenario", "seed", "steps", "agents", "switches", "groups", "faults", "messages", "run_dir"})
    EXPECT_TRUE(s.contains(key)) << key;

  std::set<int> pids;
  for (const auto& a : s["agents"]) pids.insert(a["pid"].get<int>());
  const json field = read_json(dir + "/field_service.report.json");
  pids.insert(field["pid"].get<int>());
  EXPECT_EQ(pids.size(), 4u) << "field service + 3 agents, each its own process";
  for (int pid : pids) EXPECT_FALSE(alive(pid)) << "pid " << pid << " left running";
  EXPECT_TRUE(processes_mentioning(dir).empty());

  // Every reading is the field at the pose plus at most 3% relative noise (the scenario's).
  const scenario::Scenario sc = scenario::load_scenario_file(scenario_path("bowl"));
  const field::World world(sc.world, sc.seed);
  ASSERT_GT(seen.readings.size(), 30u);
  for (const auto& r : seen.readings) {
    const double z = world.field().value(r.position);
    EXPECT_LE(std::abs(r.value - z), 0.03 * std::abs(z) + 1e-9) << "agent " << r.agent_id << " step " << r.step;
    EXPECT_GE(r.delivered_time_s, r.taken_time_s);
  }
}

TEST(SwarmRun, InjectedLatencyIsObservedOnEveryReading) {
  const std::string dir = fresh_dir("latency");
  Observed seen;
  int rc = -1;
  const json s = run_and_listen({"bowl-latency"}, dir, &seen, &rc);
  ASSERT_EQ(rc, 0) << s.dump(2);
  std::vector<double> lag_ms;
  std::size_t dropped = 0;
  for (const auto& r : seen.readings) {
    if (r.dropped) {
      ++dropped;
      continue;
    }
    EXPECT_EQ(r.deliver_step, r.step + 1) << "one whole step of latency";
    const double lag = (r.delivered_time_s - r.taken_time_s) * 1000.0;
    EXPECT_GE(lag, r.latency_ms - 0.05) << "delivered before its latency";
    EXPECT_LE(lag, r.latency_ms + 50.0);
    lag_ms.push_back(lag);
  }
  ASSERT_GT(lag_ms.size(), 50u);
  const double median = *core::median(lag_ms);
  EXPECT_GT(median, 4.0);  // log-normal, median 5 ms
  EXPECT_LT(median, 8.0);
  EXPECT_EQ(s["messages"]["dropped"].get<std::uint64_t>(), dropped);
}

TEST(SwarmRun, ProcessesGiveTheSameTrajectoriesAsTheInProcessSimulation) {
  const std::string dir = fresh_dir("determinism");
  int rc = -1;
  const json s = run_and_listen({"bowl-latency", "--seed", "5"}, dir, nullptr, &rc);
  ASSERT_EQ(rc, 0) << s.dump(2);
  scenario::Scenario sc = scenario::load_scenario_file(scenario_path("bowl-latency"));
  sc.seed = 5;
  const sim::EpisodeResult sim = sim::run_episode(sc);
  EXPECT_EQ(s["steps"].get<std::uint64_t>(), sim.steps);
  for (int i = 0; i < sc.agents.count; ++i)
    EXPECT_EQ(trajectory_difference(dir, static_cast<std::size_t>(i), sim.trajectories[i]), "");
}

TEST(SwarmRun, ABadScenarioIsRejectedBeforeAnythingStarts) {
  const std::string dir = fresh_dir("bad");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/bad.yaml";
  {
    std::ofstream f(file);
    f << "name: bad\nfield: {kind: bowl}\nnoise: {kind: gauss, sigma: 1}\n";
  }
  Child c = Child::start({bin("swarm"), "run", file, "--out", dir + "/run"}, dir + "/out.txt");
  EXPECT_EQ(c.wait(30s), 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/run")) << "no run folder for a rejected scenario";
  EXPECT_TRUE(processes_mentioning(dir).empty());
}

TEST(SwarmRun, AFolderThatAlreadyHoldsARunIsRefusedAndLeftAsItWas) {
  // The recorder appends to an existing run.db (its own restarts do that); a second run into the
  // same folder would mix two runs' steps in one database.
  const std::string dir = fresh_dir("out-taken");
  std::filesystem::create_directories(dir);
  { std::ofstream(dir + "/run.db") << "the first run"; }
  Child c = Child::start({bin("swarm"), "run", "bowl", "--out", dir}, dir + ".stdout");
  EXPECT_EQ(c.wait(30s), 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/scenario.yaml")) << "nothing was written into it";
  std::ifstream db(dir + "/run.db");
  std::string text;
  std::getline(db, text);
  EXPECT_EQ(text, "the first run");
  EXPECT_TRUE(processes_mentioning(dir).empty());
}

TEST(SwarmRun, AgentsThatAllDieBeforeTheFirstStepEndTheRunAtOnce) {
  // Every agent process exits at start (here: a flag it refuses). The run ends then, naming why,
  // instead of leaving the world to wait out its start timeout (60 s) for nobody.
  const std::string dir = fresh_dir("none-started");
  const auto t0 = std::chrono::steady_clock::now();
  Child c = Child::start({bin("swarm"), "run", "bowl", "--json", "--quiet", "--out", dir, "--agent-arg",
                          "0:--no-such-flag", "--agent-arg", "1:--no-such-flag", "--agent-arg", "2:--no-such-flag"},
                         dir + ".stdout");
  const int rc = c.wait(90s);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << c.output();
  EXPECT_EQ(rc, 1);
  EXPECT_EQ(s["reason"], "aborted: every agent process exited before the world's first step");
  EXPECT_EQ(s["process_failures"].size(), 3u) << s["process_failures"].dump(2);
  EXPECT_LT(took, 40.0) << "the run did not wait for the world's 60 s start timeout";
  EXPECT_TRUE(processes_mentioning(dir).empty());
}

TEST(SwarmRun, CtrlCStopsEveryProcessAndExits130) {
  const std::string dir = fresh_dir("interrupt");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/slow.yaml";
  {
    std::ofstream f(file);
    f << "name: slow\nseed: 3\nfield: {kind: bowl}\nnoise: {kind: none}\n"
         "agents: {count: 3, region: {min: [0, 0], max: [1, 1]}, max_step: 0.05}\n"
         "strategy: {type: gradient, step: 0.01}\nclock: {mode: wallclock, rate_hz: 10}\n"
         "stop: {max_steps: 10000, distance_tolerance: 0.01}\n";
  }
  const runtime::DomainLease domain;
  dds::Participant p(on_domain(domain));
  dds::Reader<msg::Pose> poses(p);
  Child c = Child::start({bin("swarm"), "run", file, "--json", "--quiet", "--out", dir + "/run", "--domain",
                          std::to_string(domain.domain())},
                         dir + "/out.txt");
  // Wait until every agent steps, then interrupt the launcher as a terminal's Ctrl-C would.
  ASSERT_TRUE(wait_for_steps(poses, 3, 5, 60s)) << "the agents never stepped";
  EXPECT_GE(processes_mentioning(dir + "/run").size(), 4u);
  ::kill(c.pid, SIGINT);
  EXPECT_EQ(c.wait(30s), 130);
  EXPECT_TRUE(processes_mentioning(dir + "/run").empty()) << "processes left after Ctrl-C";
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << c.output();
  EXPECT_EQ(s["reason"], "interrupted");
  EXPECT_FALSE(s["converged"].get<bool>());
}

TEST(SwarmRun, AKilledAgentIsReportedAndTheOthersCarryOnToTheSource) {
  const std::string dir = fresh_dir("kill");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/kill.yaml";
  {
    std::ofstream f(file);
    f << "name: kill\nseed: 3\nfield: {kind: bowl}\nnoise: {kind: relative, percent: 1}\n"
         "agents: {count: 3, region: {min: [0, 0], max: [1, 1]}, max_step: 0.6}\n"
         "strategy: {type: gradient, step: 0.5}\nclock: {mode: wallclock, rate_hz: 20}\n"
         "stop: {max_steps: 2000, distance_tolerance: 0.5}\non_agent_exit: continue\n";
  }
  const std::string run = dir + "/run";
  const runtime::DomainLease domain;
  dds::Participant p(on_domain(domain));
  dds::Reader<msg::Pose> poses(p);
  Child c = Child::start(
      {bin("swarm"), "run", file, "--json", "--quiet", "--out", run, "--domain", std::to_string(domain.domain())},
      dir + "/out.txt");
  // Kill agent 1 mid-run: once every agent has made a few steps.
  ASSERT_TRUE(wait_for_steps(poses, 3, 5, 60s)) << "the agents never stepped";
  const auto victims = processes_mentioning(run, "--id 1 ");
  ASSERT_EQ(victims.size(), 1u);
  const pid_t victim = victims.front();
  ::kill(victim, SIGKILL);
  const int rc = c.wait(60s);
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << c.output();
  EXPECT_TRUE(s["converged"].get<bool>()) << s.dump(2);
  EXPECT_EQ(rc, 0) << "on_agent_exit: continue, and the mission completed";
  ASSERT_EQ(s["process_failures"].size(), 1u);
  EXPECT_NE(s["process_failures"][0].get<std::string>().find("agent-1"), std::string::npos);
  EXPECT_NE(s["process_failures"][0].get<std::string>().find("SIGKILL"), std::string::npos);
  EXPECT_TRUE(processes_mentioning(run).empty());
}

// In a run of a hundred processes, the field service's once-a-second clock can be held up for
// longer than --world-timeout while the swarm is still starting; an agent that gave up then was
// never seen by the world. Before the world's first step, an agent waits 90 s.
TEST(AgentProcess, AWorldStillWaitingForItsAgentsIsNotGivenUpAfterTheWorldTimeout) {
  ProcessBed bed("startwait", scenario_path("bowl"), 2);
  const std::string& dir = bed.dir;
  auto& poses = bed.poses;
  auto& clock = bed.clock;
  // The world waits for two agents; only agent 0 comes.
  Child field = Child::start(bed.with({bin("swarm-field-service"), "--start-timeout", "60"}), dir + "/field.out");
  Child agent = Child::start(bed.with({bin("swarm-agent"), "--id", "0", "--world-timeout", "1"}), dir + "/agent.out");
  const StopOnExit cleanup{{&agent, &field}};
  // Once the agent is up and has heard the waiting world's clock (step 0), silence the world for
  // three times the agent's --world-timeout: the agent must still be there.
  ASSERT_TRUE(wait_for_agent_and_clock(poses, clock, 0, 60s)) << "agent 0 or the world never came up";
  int status = 0;
  ASSERT_EQ(::waitpid(agent.pid, &status, WNOHANG), 0) << "the agent exited before the world went silent";
  ::kill(field.pid, SIGSTOP);
  std::this_thread::sleep_for(3s);  // the silence under test (not a wait for anything)
  // The agent's loop (which looks at the world's silence every 25 ms at most) has run since: it has
  // seen a silence of 3 s, however late the machine scheduled it.
  EXPECT_TRUE(wait_until_it_ran(agent.pid, 30s)) << "the agent's main thread never ran after the world went silent";
  EXPECT_EQ(::waitpid(agent.pid, &status, WNOHANG), 0)
      << "the agent gave up on a world that had not started (exit " << WEXITSTATUS(status) << ")";
  ::kill(field.pid, SIGCONT);
}

// The world's first step waits until the recorder has matched every agent's group-message writer
// (RUN_DIR/recorder.seen.json, "group_writers_from"), as it waits for the measurement writers:
// both topics are volatile, so a sample written before the recorder's reader matched the writer
// never reaches it. Before, the gate left group messages out; a group that formed in the first
// steps of a fast lock-step run lost all 13 of one agent's group messages from the recording (CI).
TEST(FieldServiceProcess, TheFirstStepWaitsUntilTheRecorderHasMatchedEveryAgentsGroupMessageWriter) {
  ProcessBed bed("recorder-group-gate", scenario_path("bowl"), 1);
  const std::string& dir = bed.dir;
  auto& poses = bed.poses;
  auto& clock = bed.clock;
  // The recorder's file as a recorder writes it (this test plays the recorder): everything the
  // world waits for but agent 0's group-message writer.
  const auto write_seen = [&](const json& group_writers) {
    const json j = {{"pid", ::getpid()},
                    {"processes", {"agent-0", "field_service"}},
                    {"poses_from", {"agent-0"}},
                    {"clock_from", {"field_service"}},
                    {"readings_for", {0}},
                    {"measurement_writers_from", {"agent-0"}},
                    {"group_writers_from", group_writers}};
    std::ofstream(dir + "/recorder.seen.json.tmp") << j.dump() << "\n";
    std::filesystem::rename(dir + "/recorder.seen.json.tmp", dir + "/recorder.seen.json");
  };
  write_seen(json::array());
  Child field = Child::start(
      bed.with({bin("swarm-field-service"), "--start-timeout", "60", "--wait-for-recorder", "60"}), dir + "/field.out");
  Child agent = Child::start(bed.with({bin("swarm-agent"), "--id", "0"}), dir + "/agent.out");
  const StopOnExit cleanup{{&agent, &field}};
  ASSERT_TRUE(wait_for_agent_and_clock(poses, clock, 0, 60s)) << "agent 0 or the world never came up";
  // The waiting world repeats its clock once a second: two repeats, and every one still at step 0.
  msg::Step latest = 0;
  int repeats = 0;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (repeats < 2 && std::chrono::steady_clock::now() < deadline) {
    for (const auto& s : clock.take())
      if (s.valid) ++repeats, latest = std::max(latest, s.data.step);
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GE(repeats, 2) << "the waiting world stopped repeating its clock";
  EXPECT_EQ(latest, 0u) << "the world stepped before the recorder had matched agent 0's group-message writer";
  // The recorder matches it: the world steps.
  write_seen(json::array({"agent-0"}));
  const auto stepped_by = std::chrono::steady_clock::now() + 30s;
  while (latest == 0 && std::chrono::steady_clock::now() < stepped_by) {
    for (const auto& s : clock.take())
      if (s.valid) latest = std::max(latest, s.data.step);
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GT(latest, 0u) << "the world never stepped once the recorder had matched every writer it waits for";
}

// clock.start: met. The world's first step waits, after every agent's first pose, until every
// agent has said (agent_ready) that it has seen every other's pose. `swarm bench` (e) measured
// the start-up within its lock-step run, and in CI the stepping ended before the agents had met
// (ready_s null). The test plays agent 1 from its own participant ("agent-1"): it poses, but its
// presence, the pose a gradient agent 0 reads of it, is held back; so agent 0 never meets it.
TEST(FieldServiceProcess, WithClockStartMetTheFirstStepWaitsUntilEveryAgentHasSeenEveryOther) {
  const std::string scenario = write_scenario(fresh_dir("met-gate-scenario"), "met",
                                              "name: met\n"
                                              "field: {kind: bowl, center: [10, 10], weights: [1, 2]}\n"
                                              "agents: {count: 2, region: {min: [0, 0], max: [2, 2]}}\n"
                                              "strategy: {type: gradient, step: 0.5, perturbation: 0.05}\n"
                                              "clock: {mode: lockstep, start: met, dt: 0.1, step_timeout_s: 30}\n"
                                              "stop: {max_steps: 50}\n");
  ProcessBed bed("met-gate", scenario, 2);
  const std::string& dir = bed.dir;
  auto& clock = bed.clock;
  dds::ParticipantOptions as_agent_1 = on_domain(bed.domain);
  as_agent_1.identity = "agent-1";
  dds::Participant agent_1(as_agent_1);
  dds::Writer<msg::Pose> pose_1(agent_1);
  dds::Writer<msg::Pose, dds::PresenceTopic> presence_1(agent_1);
  dds::Writer<msg::Event> events_1(agent_1);
  Child field = Child::start(bed.with({bin("swarm-field-service"), "--start-timeout", "60"}), dir + "/field.out");
  Child agent = Child::start(bed.with({bin("swarm-agent"), "--id", "0"}), dir + "/agent.out");
  const StopOnExit cleanup{{&agent, &field}};
  const auto log_has = [&](const std::string& text) { return file_has(dir + "/field_service.log", text); };
  const auto until = [](const std::function<bool()>& done, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
    return done();
  };
  ASSERT_TRUE(until([&] { return pose_1.matched_readers() > 0 && events_1.matched_readers() > 0; }, 60s))
      << "the world's pose and event readers never matched the test's writers";
  msg::Pose p;
  p.agent_id = 1;
  p.position = Vec3(1, 1, 0);
  pose_1.write(p);
  // Agent 1's word that it has met agent 0, and a forged word for agent 0 (agent 1's writer, agent
  // 0's id): the first counts, the second must not.
  const auto ready = [](std::uint64_t seq, msg::AgentId who) {
    return msg::Event{2, seq, 0, 0.0, "agent", "agent_ready", 0, json{{"agent", who}}.dump()};
  };
  events_1.write(ready(1, 1));
  events_1.write(ready(2, 0));
  ASSERT_TRUE(until([&] { return log_has("all 2 agents present"); }, 60s)) << "the world never saw both agents";
  // The waiting world repeats its clock once a second: three clocks (the first and two repeats),
  // every one still at step 0.
  msg::Step latest = 0;
  int clocks = 0;
  (void)until(
      [&] {
        for (const auto& s : clock.take())
          if (s.valid) ++clocks, latest = std::max(latest, s.data.step);
        return clocks >= 3;
      },
      30s);
  ASSERT_GE(clocks, 3) << "the waiting world stopped repeating its clock";
  EXPECT_EQ(latest, 0u) << "the world stepped before agent 0 had seen agent 1";
  // Agent 1's presence: agent 0 meets it and says so, and the world steps.
  presence_1.write(p);
  EXPECT_TRUE(until(
      [&] {
        for (const auto& s : clock.take())
          if (s.valid) latest = std::max(latest, s.data.step);
        return latest > 0;
      },
      30s))
      << "the world never stepped once every agent had met every other";
  EXPECT_TRUE(until([&] { return log_has("every agent has seen every other"); }, 30s))
      << "the world stepped, but not through its gate";
}

// ... and from the writers' side: in a recorded run (RUN_DIR/recorder.ready) an agent writes its
// first pose only once its measurement and group-message writers have matched the recorder's
// readers. Discovery is not symmetric: the recorder had matched an agent's group-message writer
// (the gate above) while that writer had not learnt of the recorder's reader, and all 17 of the
// agent's group messages were lost from the recording (CI, thesis-6.3.3-p0.91).
TEST(AgentProcess, InARecordedRunTheFirstPoseWaitsUntilTheRecorderHasMatchedItsVolatileWriters) {
  ProcessBed bed("agent-recorder-gate", scenario_path("bowl"), 1);
  const std::string& dir = bed.dir;
  auto& poses = bed.poses;                          // (transient-local: a pose written before it matched still comes)
  std::ofstream(dir + "/recorder.ready") << "0\n";  // a launcher has started a recorder (not yet up)
  Child agent = Child::start(bed.with({bin("swarm-agent"), "--id", "0", "--log-level", "debug"}), dir + "/agent.out");
  Child recorder;
  const StopOnExit cleanup{{&agent, &recorder}};
  const auto log_has = [&](const std::string& text) { return file_has(dir + "/agent-0.log", text); };
  const auto waiting_since = std::chrono::steady_clock::now();
  while (!log_has("waiting until the recorder's readers") && std::chrono::steady_clock::now() < waiting_since + 30s)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(log_has("waiting until the recorder's readers")) << "the agent never waited for the recorder";
  ASSERT_TRUE(wait_until_it_ran(agent.pid, 30s)) << "the agent's main thread never ran";
  // The recorder comes: the agent's writers match its readers, and the first pose goes out, written
  // (its DDS source timestamp, the wall clock) after the recorder was started.
  const std::int64_t recorder_started_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  recorder = Child::start(bed.with({bin("swarm-recorder")}), dir + "/recorder.out");
  std::optional<std::int64_t> posed_ns;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!posed_ns && std::chrono::steady_clock::now() < deadline) {
    for (const auto& s : poses.take())
      if (s.valid && s.data.agent_id == 0 && !posed_ns) posed_ns = s.source_timestamp_ns;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(posed_ns.has_value()) << "agent 0 never posed once the recorder was up";
  EXPECT_GE(*posed_ns, recorder_started_ns)
      << "agent 0 posed " << (recorder_started_ns - *posed_ns) * 1e-9 << " s before the recorder was started";
  EXPECT_FALSE(log_has("have not matched the recorder")) << "the agent went on after its timeout, not on the match";
}

// A wall-clock agent's timer starts at the world's first step. Before, it ran from the agent's
// own start: while the world waited for the others, the agent's tick was overdue, it waited with
// a timeout of zero (one core spent spinning per agent, which slowed a large start-up by
// minutes; `swarm bench` (i) measures that CPU), and at the first step it caught up with a burst
// of steps published at once.
TEST(AgentProcess, AWallClockAgentThatWaitedForTheWorldStepsAtItsRateWithoutABurst) {
  const std::string file =
      write_scenario(fresh_dir("wallclock-start-scenario"), "wall",
                     "name: wall\nseed: 3\nfield: {kind: bowl}\nnoise: {kind: none}\n"
                     "agents: {count: 2, region: {min: [0, 0], max: [1, 1]}, max_step: 0.05}\n"
                     "strategy: {type: gradient, step: 0.01}\nclock: {mode: wallclock, rate_hz: 10}\n"
                     "stop: {max_steps: 10000, distance_tolerance: 0.01}\n");
  ProcessBed bed("wallclock-start", file, 0);
  const std::string& dir = bed.dir;
  auto& poses = bed.poses;
  auto& clock = bed.clock;
  Child field = Child::start(bed.with({bin("swarm-field-service"), "--start-timeout", "60"}), dir + "/field.out");
  Child first = Child::start(bed.with({bin("swarm-agent"), "--id", "0"}), dir + "/agent0.out");
  Child second;
  const StopOnExit cleanup{{&first, &second, &field}};

  // 1. The world waits for agent 1, which is not there: agent 0 waits too, for more world clock
  // repeats (at least a second apart) than the pose history of 8 has room for periods (10 Hz),
  // which is what a timer running from the agent's own start would have caught up on at once.
  ASSERT_TRUE(wait_for_agent_and_clock(poses, clock, 0, 60s)) << "agent 0 or the world never came up";
  ASSERT_TRUE(wait_for_clock_repeats(clock, 3, 30s)) << "the waiting world stopped repeating its clock";

  // 2. Agent 1 comes, the world starts: agent 0's steps come one per period, not all at once.
  second = Child::start(bed.with({bin("swarm-agent"), "--id", "1"}), dir + "/agent1.out");
  std::map<msg::Step, std::int64_t> published;  // agent 0: step -> its pose's source timestamp
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (published.size() < 12 && std::chrono::steady_clock::now() < deadline) {
    for (auto& s : poses.take())
      if (s.valid && s.data.agent_id == 0 && s.data.step > 0) published.try_emplace(s.data.step, s.source_timestamp_ns);
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GE(published.size(), 12u) << "agent 0 did not step";
  // Every step from the first arrived (a burst of more than the pose topic's history of 8 at
  // once would have overrun this reader), and they were spread over their periods.
  for (msg::Step k = 1; k <= 11; ++k)
    ASSERT_TRUE(published.count(k)) << "agent 0's pose of step " << k << " never arrived";
  const double first_ten_s = static_cast<double>(published.at(11) - published.at(1)) * 1e-9;
  EXPECT_GT(first_ten_s, 0.7) << "steps 1-11 of agent 0 came within " << first_ten_s << " s (10 periods are 1 s)";
  EXPECT_LT(first_ten_s, 3.0);
}
