// strategy.groups: many in process (issue 18, items 2-3): several N_min groups at once, never
// sharing an agent, each dissolving on its own SNR condition, and no request for more agents
// than the swarm has.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shipped.hpp"
#include "swarm/sim/simulation.hpp"

using namespace swarm;
using swarm::testing::shipped;

namespace {

// The groups alive after each recorded change, replayed from the episode's group records.
struct Timeline {
  std::size_t most_at_once = 0;          // concurrent groups, at most
  std::vector<std::string> shared;       // an agent counted in two live groups
  std::vector<std::string> below_n_min;  // committed below N_min without saying why
  std::map<msg::GroupId, msg::Step> formed, dissolved;
  std::map<msg::GroupId, std::size_t> alive_at_dissolve;  // groups alive when each one dissolved
};

Timeline replay(const sim::EpisodeResult& r) {
  Timeline t;
  std::map<msg::GroupId, std::vector<msg::AgentId>> live;
  for (const auto& g : r.groups) {
    if (g.kind == "committed") {
      live[g.group_id] = g.members;
      t.formed.emplace(g.group_id, g.step);
      if (g.members.size() < g.n_min && g.reason.find("N < N_min") == std::string::npos)
        t.below_n_min.push_back(std::to_string(g.group_id) + ": " + g.reason);
    } else if (g.kind == "dissolved") {
      t.alive_at_dissolve[g.group_id] = live.size();
      t.dissolved.emplace(g.group_id, g.step);
      live.erase(g.group_id);
    } else if (g.kind != "refused" && live.count(g.group_id)) {
      live[g.group_id] = g.members;  // member_lost, recruited, merged: the members after it
    }
    std::map<msg::AgentId, msg::GroupId> owner;
    for (const auto& [gid, members] : live)
      for (const msg::AgentId a : members)
        if (const auto [it, fresh] = owner.emplace(a, gid); !fresh)
          t.shared.push_back("agent " + std::to_string(a) + " in groups " + std::to_string(it->second) + " and " +
                             std::to_string(gid) + " at step " + std::to_string(g.step));
    t.most_at_once = std::max(t.most_at_once, live.size());
  }
  return t;
}

}  // namespace

// many-groups-24, seed 1: agents whose Razumikhin condition fails in different parts of the
// field each form a group of their own N_min; groups run side by side with disjoint members,
// and one group's SNR back-switch dissolves it while others go on.
TEST(ManyGroups, SeveralDisjointGroupsRunAtOnceAndEachDissolvesOnItsOwn) {
  scenario::Scenario s = shipped("many-groups-24");
  s.seed = 1;
  const sim::EpisodeResult r = sim::run_episode(s, {false});
  const Timeline t = replay(r);
  EXPECT_GE(t.most_at_once, 3u);
  EXPECT_TRUE(t.shared.empty()) << t.shared.front();
  EXPECT_TRUE(t.below_n_min.empty()) << t.below_n_min.front();
  // Some groups dissolve while another group is still running, each at its own step.
  std::set<msg::Step> steps;
  std::size_t alone = 0;
  for (const auto& [gid, at] : t.dissolved) {
    steps.insert(at);
    alone += t.alive_at_dissolve.at(gid) >= 2;
  }
  EXPECT_GE(t.dissolved.size(), 2u);
  EXPECT_EQ(steps.size(), t.dissolved.size());
  EXPECT_GE(alone, 2u);
  // Every dissolution is a group's own SNR back-switch.
  for (const auto& g : r.groups) {
    if (g.kind == "dissolved") {
      EXPECT_NE(g.reason.find("SNR"), std::string::npos) << g.reason;
    }
  }
  // Small groups of their own N_min (3-5 agents) form, not one group of everyone.
  std::size_t small = 0;
  for (const auto& g : r.groups) small += g.kind == "committed" && g.members.size() <= 5;
  EXPECT_GE(small, 3u);
}

// A request whose eq. (102) bound exceeds the swarm asks for every agent, never for more (the
// wire refuses a request or switch with N_min above the agent count, so over DDS such a request
// never resolved: thesis-6.3.3-p0.90 with groups: many, seed 45, asked for N_min 23 of 5 agents
// at step 48 and the process run parted from this one at step 49).
TEST(ManyGroups, ARequestNeverAsksForMoreAgentsThanTheSwarmHas) {
  scenario::Scenario s = shipped("thesis-6.3.3-p0.90");
  s.strategy.switching.groups = scenario::Groups::many;
  const auto n = static_cast<std::uint32_t>(s.agents.count);
  bool capped = false;
  for (const std::uint64_t seed : {45u, 1u, 2u, 3u}) {
    s.seed = seed;
    const sim::EpisodeResult r = sim::run_episode(s, {false});
    for (const auto& sw : r.switches) EXPECT_LE(sw.n_min, n) << "seed " << seed << " step " << sw.step;
    for (const auto& g : r.groups) EXPECT_LE(g.n_min, n) << "seed " << seed << " step " << g.step;
    for (const auto& e : r.events)
      if (e.kind == "help_requested") {
        const auto j = nlohmann::json::parse(e.detail);
        EXPECT_LE(j["n_min"].get<std::uint32_t>(), n) << e.detail;
        capped = capped || j["reason"].get<std::string>().find("every agent joins") != std::string::npos;
      }
  }
  EXPECT_TRUE(capped);  // seed 45's second request is one
}
