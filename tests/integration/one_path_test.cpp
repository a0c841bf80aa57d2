// One path: the agents that run as processes over DDS are the agents of the in-process sweep,
// driven by the same drivers (swarm_driver), so in lock-step a seed gives one result on both
// paths and on every run, however the machine schedules the processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <tuple>

#include "swarm_process.hpp"

using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// What the recording lost, but for one sample of a transient-local writer: a sample lost on the
// wire in a burst can be overwritten in its writer's history (the topic's depth) before its repair
// (docs/RECORDING.md, "Start-up"). Nothing of a volatile writer (measurements, group messages) is
// tolerated: the agents' in-step gate (wait_for_readers_in_step) is what stops their start-up loss,
// and this is the test that saw it (all 41 of one agent's group messages).
std::string losses_beyond_startup(const json& recording) {
  if (recording.value("recorded_everything", false)) return "";
  std::string out;
  for (const auto& m : recording.value("missing", json::array())) {
    const std::string t = m.get<std::string>();
    const bool is_volatile =
        t.find(" swarm/measurement ") != std::string::npos || t.find(" swarm/group/msg ") != std::string::npos;
    if (is_volatile || t.rfind("1 of ", 0) != 0) out += t + "; ";
  }
  if (recording.value("missing", json::array()).empty()) out = "recorded_everything is not true: " + recording.dump();
  return out;
}

json run_swarm(const std::vector<std::string>& args, const std::string& dir, int* rc, std::chrono::seconds timeout) {
  std::vector<std::string> argv = {bin("swarm")};
  argv.insert(argv.end(), args.begin(), args.end());
  std::filesystem::create_directories(dir);
  Child c = Child::start(argv, dir + "/out.json");
  *rc = c.wait(timeout);
  return json::parse(c.output(), nullptr, false);
}

// "" when a and b are equal: the same keys, strings and booleans equal, numbers within 1e-9
// (relative to their size, or absolute below 1).
std::string difference(const json& a, const json& b, const std::string& where) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (std::abs(x - y) <= 1e-9 * std::max(1.0, std::max(std::abs(x), std::abs(y)))) return "";
    return where + ": " + a.dump() + " in process, " + b.dump() + " over DDS";
  }
  if (a.type() != b.type()) return where + ": " + a.dump() + " in process, " + b.dump() + " over DDS";
  if (a.is_array()) {
    if (a.size() != b.size()) return where + ": " + a.dump() + " in process, " + b.dump() + " over DDS";
    for (std::size_t i = 0; i < a.size(); ++i)
      if (auto d = difference(a[i], b[i], where + "[" + std::to_string(i) + "]"); !d.empty()) return d;
    return "";
  }
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) return where + "." + k + ": missing over DDS";
      if (auto d = difference(v, b[k], where + "." + k); !d.empty()) return d;
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) return where + "." + k + ": missing in process";
    return "";
  }
  return a == b ? "" : where + ": " + a.dump() + " in process, " + b.dump() + " over DDS";
}

// A process that keeps one core busy for as long as it lives.
struct CpuHog {
  pid_t pid = ::fork();
  CpuHog() {
    if (pid == 0) {
      volatile std::uint64_t x = 0;
      for (;;) x = x + 1;
    }
  }
  ~CpuHog() {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
};

// `swarm sweep S --seeds N --episodes --json` in process and with --mode dds (runs in DIR/runs).
struct Sweeps {
  json in, dds;
  int rc_in = -1, rc_dds = -1;
};
Sweeps sweep_both_ways(const std::string& scenario, int seeds, const std::string& dir,
                       std::chrono::seconds dds_timeout) {
  Sweeps w;
  const std::string n = std::to_string(seeds);
  w.in = run_swarm({"sweep", scenario, "--seeds", n, "--json", "--quiet", "--episodes"}, dir + "/in", &w.rc_in, 300s);
  w.dds = run_swarm({"sweep", scenario, "--seeds", n, "--json", "--quiet", "--episodes", "--mode", "dds", "--runs-dir",
                     dir + "/runs"},
                    dir + "/dds", &w.rc_dds, dds_timeout);
  return w;
}

struct Case {
  const char* scenario;
  int seeds;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario << ", " << c.seeds << " seeds"; }

class OnePath : public ::testing::TestWithParam<Case> {};

}  // namespace

// `swarm sweep S --seeds N --mode dds --episodes` and the same in process: per-episode figures
// equal, every field. (The fault-* scenarios are left out: they kill, pause and partition
// processes at wall-clock moments that an in-process episode does not have.)
TEST_P(OnePath, TheSweepOverDdsGivesTheInProcessSweepEpisodeByEpisode) {
  const Case c = GetParam();
  const std::string dir = fresh_dir(std::string("one-path-") + c.scenario);
  const auto [in, dds, rc_in, rc_dds] = sweep_both_ways(c.scenario, c.seeds, dir, 1500s);
  ASSERT_FALSE(in.is_discarded());
  ASSERT_FALSE(dds.is_discarded());
  EXPECT_EQ(rc_in, 0) << in.dump();
  EXPECT_EQ(rc_dds, 0) << dds.dump();
  EXPECT_EQ(in["failed"].get<int>(), 0) << in["errors"].dump();
  EXPECT_EQ(dds["failed"].get<int>(), 0) << dds["errors"].dump();
  ASSERT_EQ(in["list"].size(), static_cast<std::size_t>(c.seeds));
  EXPECT_EQ(difference(in["list"], dds["list"], "list"), "");
  // Every run recorded everything its publishers wrote.
  for (const auto& run : std::filesystem::directory_iterator(dir + "/runs")) {
    const json s = read_json((run.path() / "summary.json").string());
    EXPECT_EQ(losses_beyond_startup(s["recording"]), "") << run.path();
    EXPECT_EQ(s["invariant_violations"].get<int>(), 0) << run.path() << ": " << s["violations"].dump();
  }
}

INSTANTIATE_TEST_SUITE_P(
    ShippedScenarios, OnePath,
    ::testing::Values(Case{"bowl", 5}, Case{"bowl-latency", 5}, Case{"thesis-5.4-pair", 5}, Case{"thesis-5.4-eight", 2},
                      Case{"thesis-6.3.1-r5", 5}, Case{"thesis-6.3.1-r10", 5}, Case{"thesis-6.3.1-r20", 5},
                      Case{"thesis-6.3.1-r60", 5}, Case{"thesis-6.3.2-mu1.1", 5}, Case{"thesis-6.3.2-mu1.3", 5},
                      Case{"thesis-6.3.3-p0.90", 5}, Case{"thesis-6.3.3-p0.91", 5}, Case{"thesis-6.4.5-pair", 3},
                      Case{"thesis-6.4.5-four", 3}, Case{"thesis-6.4.5-switching", 3}, Case{"tracking-two-targets", 3},
                      Case{"thesis-7.4-cylinder", 2}, Case{"thesis-7.4-ellipsoid", 2},
                      // strategy.groups: many at 24 agents: several groups at once (about 40-120 s).
                      Case{"many-groups-24", 1}),
    [](const ::testing::TestParamInfo<Case>& i) {
      std::string n = i.param.scenario;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

// Ten `swarm run`s of one seed, with a process keeping a core busy beside them: one result (the
// run that used to part at its switch back to individual exploration).
TEST(OnePathRepeat, TenRunsOfOneSeedGiveOneResultBesideACpuHog) {
  CpuHog hog;
  ASSERT_GT(hog.pid, 0);
  const std::string dir = fresh_dir("one-path-ten");
  json first;
  std::vector<json> trajectories;
  for (int i = 0; i < 10; ++i) {
    int rc = -1;
    const std::string out = dir + "/run-" + std::to_string(i);
    const json s = run_swarm({"run", "thesis-6.3.2-mu1.3", "--seed", "1", "--json", "--quiet", "--out", out + "/run"},
                             out, &rc, 300s);
    ASSERT_FALSE(s.is_discarded()) << "run " << i;
    EXPECT_EQ(rc, 0) << "run " << i << ": " << s.dump();
    EXPECT_EQ(losses_beyond_startup(s["recording"]), "") << "run " << i;
    json result = {{"steps", s["steps"]}, {"final_distance", s["final_distance"]}, {"switches", s["switches"]}};
    // The switches, whatever order the launcher saw the agents of one step publish them in.
    std::vector<std::tuple<std::uint64_t, int, std::string, std::string>> sw;
    for (const auto& x : s["switches"]) sw.emplace_back(x["step"], x["agent"], x["from"], x["to"]);
    std::sort(sw.begin(), sw.end());
    result["switches"] = sw;
    json traj = json::array();
    for (int a = 0; a < 3; ++a)
      traj.push_back(read_json(out + "/run/agent-" + std::to_string(a) + ".report.json")["trajectory"]);
    if (i == 0) {
      first = result;
      trajectories.push_back(traj);
      continue;
    }
    EXPECT_EQ(result["steps"], first["steps"]) << "run " << i;
    EXPECT_EQ(result["final_distance"], first["final_distance"]) << "run " << i;
    EXPECT_EQ(traj, trajectories.front()) << "run " << i << " took other trajectories";
  }
}

namespace {
// The fault-* setting (thesis-6.3.2-mu1.3 with five agents, one group of five from k = 86, seed 1)
// with one fault: at step 120 the highest-id member of the group (agent 4) is stopped (SIGSTOP)
// for 1.5 s, three leases of the group protocol and below the agents' forced step (half of
// clock.step_timeout_s, 5 s), then continued (SIGCONT).
std::string stalled_member_scenario(const std::string& dir) {
  std::ifstream in(scenario_path("fault-kill-member"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = text.substr(0, text.find("\nfaults:")) +
         "\nfaults:\n  - {kind: pause, step: 120, target: group_member, duration_s: 1.5}\n";
  const std::string name = "name: fault-kill-member";
  text.replace(text.find(name), name.size(), "name: stalled-member");
  return write_scenario(dir, "stalled-member", text);
}
}  // namespace

// In lock-step the world waits for every live agent, and the group protocol's time is the world
// step's: a member stopped for longer than the protocol's lease inside one step loses nothing
// (before, its leader dropped it after 0.5 s of wall-clock silence and it left the group itself on
// waking, `group_removed` "silent for ... longer than the lease (paused?)", and the run parted
// from the in-process one). The in-process episode has no fault: the two must agree in every
// field all the same.
TEST(OnePathStall, AMemberStoppedLongerThanTheLeaseButShorterThanTheStepTimeoutChangesNothing) {
  const std::string dir = fresh_dir("one-path-stall");
  const std::string file = stalled_member_scenario(dir);
  const auto [in, dds, rc_in, rc_dds] = sweep_both_ways(file, 1, dir, 600s);
  ASSERT_FALSE(in.is_discarded());
  ASSERT_FALSE(dds.is_discarded());
  EXPECT_EQ(rc_in, 0) << in.dump();
  EXPECT_EQ(rc_dds, 0) << dds.dump();
  ASSERT_EQ(dds["failed"].get<int>(), 0) << dds["errors"].dump();
  EXPECT_EQ(difference(in["list"], dds["list"], "list"), "");
  int runs = 0;
  for (const auto& run : std::filesystem::directory_iterator(dir + "/runs")) {
    ++runs;
    const json s = read_json((run.path() / "summary.json").string());
    // The stop happened, to a member of the group, and ended.
    std::vector<std::string> faults;
    for (const auto& f : s["faults"])
      faults.push_back(f["kind"].get<std::string>() + ":" + f["detail"].value("fault", ""));
    std::sort(faults.begin(), faults.end());
    EXPECT_EQ(faults, (std::vector<std::string>{"fault_ended:resume", "fault_injected:pause"})) << s["faults"].dump(2);
    for (const auto& f : s["faults"])
      if (f["kind"] == "fault_injected") EXPECT_EQ(f["detail"].value("process", ""), "agent-4") << f.dump();
    // Nobody left or lost the group, and no step was forced.
    ASSERT_EQ(s["groups"].size(), 1u) << s["groups"].dump(2);
    EXPECT_EQ(s["groups"][0]["members"].size(), 5u) << s["groups"].dump(2);
    for (int a = 0; a < 5; ++a) {
      const json rep = read_json((run.path() / ("agent-" + std::to_string(a) + ".report.json")).string());
      const json& counts = rep["groups"]["event_counts"];
      EXPECT_EQ(counts.value("removed", 0), 0) << "agent " << a << ": " << rep["groups"]["events"].dump(2);
      EXPECT_EQ(counts.value("member_lost", 0), 0) << "agent " << a << ": " << rep["groups"]["events"].dump(2);
      EXPECT_EQ(rep["forced_steps"].get<int>(), 0) << "agent " << a;
    }
    EXPECT_EQ(s["invariant_violations"].get<int>(), 0) << s["violations"].dump();
  }
  EXPECT_EQ(runs, 1);
}
