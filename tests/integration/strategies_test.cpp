// The strategies across processes: the switching strategy with its groups over real DDS gives
// the in-process trajectories, and a group survives the SIGKILL of the member computing its
// estimate with the filter's state intact.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "swarm/dds/topics.hpp"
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
  Child c = Child::start({bin("swarm"), "run", "thesis-6.3.3-p0.90", "--json", "--quiet", "--out", dir}, dir + ".stdout");
  const int rc = c.wait(120s);
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << c.output();
  ASSERT_EQ(rc, 0) << s.dump(2);
  const sim::EpisodeResult sim = sim::run_episode(scenario::load_scenario_file(scenario_path("thesis-6.3.3-p0.90")));
  EXPECT_EQ(s["steps"].get<std::uint64_t>(), sim.steps);
  EXPECT_EQ(s["converged"].get<bool>(), sim.converged);
  for (std::size_t i = 0; i < sim.trajectories.size(); ++i) {
    const json rep = read_json(dir + "/agent-" + std::to_string(i) + ".report.json");
    const auto& traj = rep["trajectory"];
    EXPECT_EQ(traj.size(), sim.trajectories[i].size()) << "agent " << i;
    for (std::size_t k = 0; k < std::min(traj.size(), sim.trajectories[i].size()); ++k)
      if (traj[k][0].get<double>() != sim.trajectories[i][k].x() || traj[k][1].get<double>() != sim.trajectories[i][k].y()) {
        ADD_FAILURE() << "agent " << i << " leaves the in-process trajectory at step " << k << ": (" << traj[k][0] << ", "
                      << traj[k][1] << ") instead of (" << sim.trajectories[i][k].x() << ", " << sim.trajectories[i][k].y() << ")";
        break;
      }
  }
  // The same switches (agent, step, direction) ...
  std::multiset<std::tuple<std::uint32_t, std::uint64_t, std::string, std::string>> dds_sw, sim_sw;
  for (const auto& w : s["switches"])
    dds_sw.emplace(w["agent"].get<std::uint32_t>(), w["step"].get<std::uint64_t>(), w["from"].get<std::string>(),
                   w["to"].get<std::string>());
  for (const auto& w : sim.switches)
    sim_sw.emplace(w.agent_id, w.step, msg::to_string(w.from), msg::to_string(w.to));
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
  // Four agents cooperate from the first step (Sec. 6.3.1's light field); once the group's
  // estimates flow, the member computing them is killed with SIGKILL. Another member must take
  // over from the last published estimate: the next estimate comes from a different member, for
  // the next steps, with the covariance continuing (not restarted from P0), and the group of
  // three reaches the light.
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
         "clock: {mode: lockstep, dt: 0.1, step_timeout_s: 8}\n"
         "stop: {max_steps: 400, distance_tolerance: 0.25, require: any}\non_agent_exit: continue\n";
  }
  const runtime::DomainLease domain;
  dds::Participant p(dds::ParticipantOptions{static_cast<dds_domainid_t>(domain.domain())});
  dds::Reader<msg::GroupEstimate> estimates(p);
  dds::Reader<msg::Event> events(p);
  std::vector<json> takeovers;
  const auto take_events = [&] {
    for (auto& e : events.take())
      if (e.valid && e.data.kind == "estimator_takeover") takeovers.push_back(json::parse(e.data.detail));
  };
  const std::string run = dir + "/run";
  Child c = Child::start({bin("swarm"), "run", file, "--json", "--quiet", "--out", run, "--domain", std::to_string(domain.domain())},
                         dir + "/out.txt");
  std::vector<msg::GroupEstimate> seen;
  std::size_t samples = 0;
  std::optional<msg::AgentId> victim;
  std::uint64_t killed_after = 0;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (::waitpid(c.pid, &status, WNOHANG) != c.pid) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "swarm run did not finish";
    for (auto& e : estimates.take()) {
      ++samples;
      if (e.valid && !e.data.state.empty()) seen.push_back(e.data);
    }
    if (!victim && seen.size() >= 5) {
      victim = seen.back().estimator_id;
      killed_after = seen.back().step;
      const auto pids = processes_mentioning(run, "--id " + std::to_string(*victim) + " ");
      ASSERT_EQ(pids.size(), 1u);
      ::kill(pids.front(), SIGKILL);
    }
    take_events();
    std::this_thread::sleep_for(2ms);
  }
  take_events();
  for (auto& e : estimates.take())
    if (e.valid && !e.data.state.empty()) seen.push_back(e.data);
  ASSERT_TRUE(victim.has_value()) << "no group estimates seen (" << samples << " samples)";
  const json s = json::parse(c.output(), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << c.output();
  EXPECT_TRUE(s["converged"].get<bool>()) << s.dump(2);
  // The last estimate of the victim and the first of its successor.
  const msg::GroupEstimate* before = nullptr;
  const msg::GroupEstimate* after = nullptr;
  for (const auto& e : seen) {
    if (e.estimator_id == *victim && (!before || e.step > before->step)) before = &e;
    if (e.estimator_id != *victim && e.step > killed_after && (!after || e.step < after->step)) after = &e;
  }
  ASSERT_NE(before, nullptr);
  ASSERT_NE(after, nullptr) << "no other member published an estimate after the kill";
  EXPECT_NE(after->estimator_id, *victim);
  EXPECT_EQ(after->group_id, before->group_id);
  // Continuity: the successor imported the victim's last published estimate (its event says
  // which), its first estimate is for a later step, and the field-value variance carries on at
  // the scale it had reached.
  ASSERT_EQ(takeovers.size(), 1u);
  EXPECT_EQ(takeovers[0]["previous_estimator"].get<msg::AgentId>(), *victim);
  EXPECT_EQ(takeovers[0]["agent"].get<msg::AgentId>(), after->estimator_id);
  EXPECT_EQ(takeovers[0]["from_step"].get<std::uint64_t>(), before->step);
  EXPECT_GT(after->step, before->step);
  EXPECT_LE(after->step, before->step + 15) << "the takeover took too many steps";
  ASSERT_FALSE(after->covariance.empty());
  ASSERT_FALSE(before->covariance.empty());
  EXPECT_LT(after->covariance[0], 3.0 * before->covariance[0] + 1e-9) << "the successor restarted the filter";
  EXPECT_TRUE(processes_mentioning(run).empty());
}
