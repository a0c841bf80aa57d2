// Group formation over DDS, end to end: 12 swarm-agent processes, 3 of which ask for help at
// once (swarm run --agent-arg ID:--request-help=STEP:NMIN) with overlapping neighbours (every
// agent starts in a 2 x 2 box). Checks, from GroupState samples this test reads itself in the
// run's DDS domain: three groups of N_min = 3 form, no agent is in two at once; a member killed
// with SIGKILL is removed and its group announces it (recruits a replacement or continues); the
// run's summary (swarm run --json) shows the groups and the protocol's message counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "swarm/dds/topics.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm_process.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// Stops the launcher (Ctrl-C) and, failing that, everything of the run, whatever the test did.
struct RunGuard {
  Child* launcher;
  std::string run_dir;
  ~RunGuard() {
    if (launcher->pid > 0 && ::waitpid(launcher->pid, nullptr, WNOHANG) == 0) {
      ::kill(launcher->pid, SIGINT);
      launcher->wait(20s);
    }
    for (pid_t p : processes_mentioning(run_dir)) ::kill(p, SIGKILL);
  }
};

// Latest announced state of every group, and a running check that no agent is in two live
// groups at once (the same rule as the launcher's observer).
struct GroupsSeen {
  std::map<msg::GroupId, msg::GroupState> latest;
  std::vector<msg::GroupState> all;
  std::vector<std::string> violations;

  void add(const msg::GroupState& g) {
    all.push_back(g);
    latest[g.group_id] = g;
    if (g.dissolved) return;
    for (auto m : g.members)
      for (const auto& [id, other] : latest)
        if (id != g.group_id && !other.dissolved &&
            std::find(other.members.begin(), other.members.end(), m) != other.members.end())
          violations.push_back("agent " + std::to_string(m) + " in groups " + std::to_string(id) + " and " +
                               std::to_string(g.group_id));
  }
  std::vector<msg::GroupState> live() const {
    std::vector<msg::GroupState> out;
    for (const auto& [id, g] : latest)
      if (!g.dissolved) out.push_back(g);
    return out;
  }
};

// Three requesters whose neighbourhoods overlap (some agent is among the 3 nearest of two of
// them) but none of which is among another's 4 nearest: a requester that a faster one reserves
// first is correctly refused ("not free"), which would make the test's count of groups a race.
std::set<msg::AgentId> pick_requesters(const std::vector<Vec3>& starts) {
  const auto n = starts.size();
  const auto nearest = [&](std::size_t a, std::size_t k) {
    std::vector<std::size_t> o;
    for (std::size_t i = 0; i < n; ++i)
      if (i != a) o.push_back(i);
    std::sort(o.begin(), o.end(),
              [&](auto x, auto y) { return (starts[x] - starts[a]).norm() < (starts[y] - starts[a]).norm(); });
    o.resize(std::min(k, o.size()));
    return std::set<std::size_t>(o.begin(), o.end());
  };
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      for (std::size_t c = b + 1; c < n; ++c) {
        const std::size_t r[3] = {a, b, c};
        bool apart = true, overlap = false;
        for (auto x : r)
          for (auto y : r) {
            if (x == y) continue;
            if (nearest(x, 4).count(y)) apart = false;
            for (auto z : nearest(x, 3)) overlap |= nearest(y, 3).count(z) > 0;
          }
        if (apart && overlap) return {msg::AgentId(a), msg::AgentId(b), msg::AgentId(c)};
      }
  return {0, 1, 2};
}

}  // namespace

TEST(GroupsOverDds, ThreeConcurrentRequestsFormDisjointGroupsAndAKilledMemberIsReplaced) {
  const std::string dir = fresh_dir("groups");
  // Wall clock at 10 Hz, agents barely moving, no reachable stop: the test ends the run.
  const std::string file =
      write_scenario(dir, "groups",
                     "name: groups12\nseed: 7\nfield: {kind: bowl}\nnoise: {kind: none}\n"
                     "agents: {count: 12, region: {min: [0, 0], max: [2, 2]}, max_step: 0.01}\n"
                     "strategy: {type: gradient, step: 0.001}\nclock: {mode: wallclock, rate_hz: 10}\n"
                     "stop: {max_steps: 100000, distance_tolerance: 0.0001}\non_agent_exit: continue\n");
  const runtime::DomainLease domain;
  dds::ParticipantOptions on_domain;
  on_domain.domain = static_cast<dds_domainid_t>(domain.domain());
  dds::Participant p(on_domain);
  dds::Reader<msg::GroupState> states(p);
  const std::string run = dir + "/run";
  std::vector<std::string> argv = {
      bin("swarm"), "run", file, "--json", "--quiet", "--out", run, "--domain", std::to_string(domain.domain())};
  const scenario::Scenario sc = scenario::load_scenario_file(file);
  const std::set<msg::AgentId> requesters = pick_requesters(scenario::start_positions(sc, sc.agents.count));
  for (auto r : requesters) {
    argv.push_back("--agent-arg");
    argv.push_back(std::to_string(r) + ":--request-help=30:3");
  }
  Child launcher = Child::start(argv, dir + "/out.json");
  RunGuard guard{&launcher, run};

  GroupsSeen seen;
  const auto pump = [&](std::chrono::milliseconds d) {
    const auto until = std::chrono::steady_clock::now() + d;
    do {
      for (auto& s : states.take())
        if (s.valid) seen.add(s.data);
      std::this_thread::sleep_for(10ms);
    } while (std::chrono::steady_clock::now() < until);
  };

  // 1. Three groups of N_min = 3, one per requester, no shared member.
  const auto formed_deadline = std::chrono::steady_clock::now() + 40s;
  while (seen.live().size() < 3 && std::chrono::steady_clock::now() < formed_deadline) pump(50ms);
  pump(300ms);
  const auto groups = seen.live();
  ASSERT_EQ(groups.size(), 3u) << "groups formed: " << seen.all.size() << " announcements";
  std::set<msg::AgentId> in_groups, leaders_or_requesters;
  for (const auto& g : groups) {
    EXPECT_EQ(g.n_min, 3u);
    EXPECT_EQ(g.members.size(), 3u) << "group " << g.group_id;
    EXPECT_EQ(g.change, "formed");
    int reqs = 0;
    for (auto m : g.members) {
      EXPECT_TRUE(in_groups.insert(m).second) << "agent " << m << " in two groups";
      reqs += requesters.count(m) ? 1 : 0;
    }
    EXPECT_EQ(reqs, 1) << "each group is one requester and two helpers";
  }
  EXPECT_TRUE(seen.violations.empty()) << seen.violations.front();

  // 2. SIGKILL a helper (not a requester) of the first group.
  msg::GroupState target = groups.front();
  msg::AgentId victim = 0;
  for (auto m : target.members)
    if (!requesters.count(m)) victim = m;
  ASSERT_FALSE(requesters.count(victim));
  const auto pids = processes_mentioning(run, "--id " + std::to_string(victim) + " ");
  ASSERT_EQ(pids.size(), 1u);
  ASSERT_EQ(::kill(pids.front(), SIGKILL), 0);

  // Its group announces the loss: the victim is gone from the members, and the group either
  // recruited a replacement (still 3) or continues (it cannot go below the observable minimum).
  const auto lost_deadline = std::chrono::steady_clock::now() + 15s;
  const auto victim_gone = [&] {
    const auto it = seen.latest.find(target.group_id);
    return it != seen.latest.end() && it->second.epoch > target.epoch &&
           std::find(it->second.members.begin(), it->second.members.end(), victim) == it->second.members.end();
  };
  while (!victim_gone() && std::chrono::steady_clock::now() < lost_deadline) pump(50ms);
  ASSERT_TRUE(victim_gone()) << "group " << target.group_id << " never announced the loss of agent " << victim;
  // Recruiting takes a little longer than noticing: wait for the group to settle.
  const auto settle = std::chrono::steady_clock::now() + 5s;
  while (seen.latest[target.group_id].members.size() < 3 && !seen.latest[target.group_id].dissolved &&
         std::chrono::steady_clock::now() < settle)
    pump(50ms);
  pump(500ms);
  const msg::GroupState after = seen.latest[target.group_id];
  EXPECT_FALSE(after.dissolved) << after.change << ": " << after.reason;
  EXPECT_EQ(after.members.size(), 3u) << "three free agents were left to recruit from; last change " << after.change;
  EXPECT_EQ(std::count(after.members.begin(), after.members.end(), victim), 0);
  EXPECT_TRUE(seen.violations.empty()) << seen.violations.front();
  for (const auto& g : seen.live())
    for (auto m : g.members) EXPECT_NE(m, victim);

  // 3. Ctrl-C the launcher: exit 130, the summary shows the groups and their changes.
  ::kill(launcher.pid, SIGINT);
  EXPECT_EQ(launcher.wait(30s), 130);
  launcher.pid = 0;
  const json s = json::parse(launcher.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << launcher.output();
  EXPECT_EQ(s["invariant_violations"].get<int>(), 0) << s["violations"].dump();
  ASSERT_GE(s["groups"].size(), 3u);
  bool found = false;
  for (const auto& g : s["groups"]) {
    if (g["id"].get<msg::GroupId>() != target.group_id) continue;
    found = true;
    EXPECT_GE(g["changes"].size(), 2u) << g.dump();
    EXPECT_EQ(g["members"].size(), 3u) << g.dump();
    EXPECT_EQ(g["n_min"].get<int>(), 3);
  }
  EXPECT_TRUE(found) << s["groups"].dump(2);
  EXPECT_GT(s["messages"]["group_protocol"]["sent"].get<std::uint64_t>(), 0u);
  bool killed_reported = false;
  for (const auto& f : s["process_failures"])
    killed_reported |= f.get<std::string>().find("agent-" + std::to_string(victim)) != std::string::npos;
  EXPECT_TRUE(killed_reported) << s["process_failures"].dump();
  // The requesters' own reports: each request committed, with its latency.
  for (auto r : requesters) {
    const json rep = read_json(run + "/agent-" + std::to_string(r) + ".report.json");
    ASSERT_EQ(rep["groups"]["requests"].size(), 1u);
    EXPECT_EQ(rep["groups"]["requests"][0]["result"], "committed") << rep["groups"].dump(2);
    EXPECT_LT(rep["groups"]["requests"][0]["latency_s"].get<double>(), 3.0);
    EXPECT_GT(rep["topics"]["swarm/group/msg"]["written"].get<std::uint64_t>(), 0u);
  }
  EXPECT_TRUE(processes_mentioning(run).empty()) << "processes left after Ctrl-C";
}
