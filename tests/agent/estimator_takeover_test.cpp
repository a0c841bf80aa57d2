// The cooperative step when the group's view changes under it: a member that already passed the
// measurement phase and is then made the estimator by the group's new view computes the step's
// estimate itself (from the previous estimator's published state) instead of waiting for it; an
// agent whose side of a split dissolved cooperates again when the other side recruits it back.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "swarm/agent/agent.hpp"
#include "swarm/agent/from_scenario.hpp"
#include "swarm/scenario/scenario.hpp"

using namespace swarm;
using namespace swarm::agent;

namespace {

constexpr const char* kScenario = R"(
name: takeover
seed: 3
field: {kind: bowl, center: [10, 10], weights: [1, 2]}
noise: {kind: relative, percent: 0}
agents: {count: 4, region: {min: [-1, -1], max: [1, 1]}, max_step: 0.6}
strategy: {type: cooperative, step: 0.3, filter: kalman, Q: 1, W: 1, V: 1, P0: 100, radius: 1.0, coop_step: 0.15}
)";

double bowl(const Vec3& r) { return (r.x() - 10) * (r.x() - 10) + 2 * (r.y() - 10) * (r.y() - 10); }

// Four agents on a hand-driven bus; `view` is what every agent's group-formation service says.
struct Bus {
  std::vector<AgentLogic> agents;
  std::set<msg::AgentId> live{0, 1, 2, 3};
  Membership view;
  std::map<msg::AgentId, Membership> views;  // an agent's own view, where it differs from `view`
  std::vector<msg::GroupEstimate> estimates;

  Bus() {
    const scenario::Scenario sc = scenario::parse_scenario(kScenario, "takeover");
    for (msg::AgentId i = 0; i < 4; ++i) agents.emplace_back(config_from_scenario(sc, i));
    view.role = Membership::Role::Member;
    view.group_id = 7;
    view.epoch = 1;
    view.members = {0, 1, 2, 3};
    view.estimator = 0;
    view.n_min = 4;
    for (auto& a : agents) {
      std::set<msg::AgentId> peers(live);
      peers.erase(a.config().id);
      a.set_live_peers(peers);
    }
    for (auto& a : agents) deliver_pose(a.initial_pose(0.0));
  }
  void deliver_pose(const msg::Pose& p) {
    for (auto& b : agents)
      if (b.config().id != p.agent_id) b.on_peer_pose(p);
  }
  void begin(msg::Step k) {
    for (auto& a : agents) {
      if (!live.count(a.config().id)) continue;
      msg::Reading r;
      r.agent_id = a.config().id;
      r.step = k - 1;
      r.deliver_step = k - 1;
      r.position = a.pose().position;
      r.value = bowl(a.pose().position);
      a.on_reading(r);
    }
  }
  // One call of advance for agent i; routes what it produced. True once its step is done.
  bool advance(msg::AgentId i, msg::Step k, std::string* waiting = nullptr) {
    AgentLogic& a = agents[i];
    a.on_membership(views.count(i) ? views[i] : view);
    Progress pr = a.advance(k, 0.1 * static_cast<double>(k), false);
    for (const auto& m : pr.out.measurements)
      for (auto& b : agents)
        if (b.config().id != i) b.on_peer_measurement(m);
    for (const auto& e : pr.out.estimates) {
      estimates.push_back(e);
      for (auto& b : agents)
        if (b.config().id != i) b.on_group_estimate(e);
    }
    for (const auto& w : pr.out.switches)
      for (auto& b : agents)
        if (b.config().id != i) b.on_switch(w);
    if (pr.done) deliver_pose(pr.out.pose);
    if (waiting) *waiting = pr.waiting_for;
    return pr.done;
  }
  // Every live agent's step k, to the end.
  void step(msg::Step k) {
    begin(k);
    std::set<msg::AgentId> left(live);
    std::string waiting;
    for (int round = 0; round < 20 && !left.empty(); ++round)
      for (auto it = left.begin(); it != left.end();) it = advance(*it, k, &waiting) ? left.erase(it) : std::next(it);
    ASSERT_TRUE(left.empty()) << "step " << k << " did not finish: agent " << *left.begin() << " waits for " << waiting;
  }
};

}  // namespace

TEST(EstimatorTakeover, AMemberMadeEstimatorAfterItsMeasurementPhaseComputesTheEstimateItself) {
  Bus bus;
  for (msg::Step k = 1; k <= 6; ++k) bus.step(k);
  ASSERT_FALSE(bus.estimates.empty());
  ASSERT_EQ(bus.estimates.back().estimator_id, 0u);
  const msg::GroupEstimate last_of_0 = bus.estimates.back();

  // Step 7: agent 0 publishes its measurement, then dies before computing the estimate; the
  // others pass their measurement phase and wait for agent 0's estimate.
  const msg::Step k = 7;
  bus.begin(k);
  std::string waiting;
  EXPECT_FALSE(bus.advance(0, k, &waiting)) << "agent 0 waits for the others' measurements";
  for (int round = 0; round < 3; ++round)
    for (msg::AgentId i = 1; i <= 3; ++i) EXPECT_FALSE(bus.advance(i, k, &waiting));
  EXPECT_NE(waiting.find("group estimate of step 6 from agent 0"), std::string::npos) << waiting;

  // The group's new view: agent 0 gone, agent 1 (the lowest id) estimates.
  bus.live.erase(0);
  bus.view.epoch = 2;
  bus.view.members = {1, 2, 3};
  bus.view.estimator = 1;
  for (msg::AgentId i = 1; i <= 3; ++i)
    bus.agents[i].set_live_peers([&] {
      std::set<msg::AgentId> p(bus.live);
      p.erase(i);
      return p;
    }());
  const std::size_t before = bus.estimates.size();
  EXPECT_TRUE(bus.advance(1, k, &waiting)) << "agent 1 still waits for: " << waiting;
  ASSERT_EQ(bus.estimates.size(), before + 1);
  const msg::GroupEstimate& e = bus.estimates.back();
  EXPECT_EQ(e.estimator_id, 1u);
  EXPECT_EQ(e.step, k - 1);
  EXPECT_EQ(e.targets.size(), 3u);
  ASSERT_EQ(e.covariance.size(), 9u);
  EXPECT_LT(e.covariance[0], 3.0 * last_of_0.covariance[0] + 1e-9) << "continued, not restarted from P0";
  for (msg::AgentId i = 2; i <= 3; ++i) EXPECT_TRUE(bus.advance(i, k, &waiting)) << "agent " << i << ": " << waiting;
  // The next steps run with agent 1 as the estimator.
  for (msg::Step s = k + 1; s <= k + 3; ++s) bus.step(s);
  EXPECT_EQ(bus.estimates.back().estimator_id, 1u);
  EXPECT_EQ(bus.estimates.back().step, k + 2);
}

TEST(CooperativeMembership, AnAgentWhoseSideOfASplitDissolvedCooperatesAgainWhenTheOtherSideRecruitsIt) {
  Bus bus;
  for (msg::Step k = 1; k <= 4; ++k) bus.step(k);
  ASSERT_EQ(bus.agents[0].pose().mode, msg::Mode::Cooperative);

  // A partition: agents 0 and 1 are below the minimum and dissolve their side (the service says
  // Free); agents 2 and 3 keep group 7 (epoch 2) with agent 2 as its estimator.
  Membership free;
  bus.views[0] = bus.views[1] = free;
  bus.view.epoch = 2;
  bus.view.members = {2, 3};
  bus.view.estimator = 2;
  for (msg::Step k = 5; k <= 7; ++k) bus.step(k);
  EXPECT_EQ(bus.agents[0].pose().mode, msg::Mode::Individual);
  EXPECT_EQ(bus.agents[1].pose().mode, msg::Mode::Individual);
  EXPECT_EQ(bus.estimates.back().estimator_id, 2u);

  // The heal: agent 2, the leader of group 7, recruits 0 and 1 back (epoch 3, the same group id).
  // Every member now needs 0's and 1's measurements at every step; bus.step fails if one waits.
  bus.views.clear();
  bus.view.epoch = 3;
  bus.view.members = {0, 1, 2, 3};
  bus.view.estimator = 0;
  for (msg::Step k = 8; k <= 11; ++k) bus.step(k);
  EXPECT_EQ(bus.agents[0].pose().mode, msg::Mode::Cooperative) << "agent 0 left group 7 once, and is in it again";
  EXPECT_EQ(bus.agents[1].pose().mode, msg::Mode::Cooperative);
  EXPECT_EQ(bus.estimates.back().step, 10u);
  EXPECT_EQ(bus.estimates.back().targets.size(), 4u);
}
