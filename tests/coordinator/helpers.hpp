#pragma once
// Small helpers for the scenario tests: build a lossless simulated swarm, look at its groups.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "swarm/groups/simnet.hpp"

namespace swarm::groups::testing {

// A sim whose every event is checked for safety (fails the test on the first violation).
struct CheckedSim {
  SimNet sim;
  std::string violation;
  CheckedSim(std::vector<Vec3> pos, NetConfig net = {}, Config cfg = {}, std::uint64_t seed = 7)
      : sim(seed, cfg, std::move(pos), net) {
    sim.after_event = [this](const std::string& what) {
      if (!violation.empty()) return;
      const auto v = sim.safety_violation();
      if (!v.empty()) violation = "after '" + what + "': " + v;
    };
  }
  SimNet* operator->() { return &sim; }
};

// Committed groups as seen by their running members: group id -> sorted members.
inline std::map<msg::GroupId, std::vector<msg::AgentId>> groups_of(const SimNet& sim) {
  std::map<msg::GroupId, std::vector<msg::AgentId>> out;
  for (msg::AgentId a = 1; a <= sim.size(); ++a) {
    const auto* m = sim.agent(a);
    if (!m || !sim.running(a) || m->role() != Role::Member) continue;
    out[m->group()->group_id].push_back(a);
  }
  return out;
}

inline std::vector<msg::AgentId> free_agents(const SimNet& sim) {
  std::vector<msg::AgentId> out;
  for (msg::AgentId a = 1; a <= sim.size(); ++a) {
    const auto* m = sim.agent(a);
    if (m && sim.running(a) && m->role() == Role::Free) out.push_back(a);
  }
  return out;
}

inline std::vector<msg::GroupState> announcements_with(const SimNet& sim, const std::string& change) {
  std::vector<msg::GroupState> out;
  for (const auto& s : sim.announcements())
    if (s.change == change) out.push_back(s);
  return out;
}

// n agents on a grid 4 wide with unit spacing (agent i + 1 at (i % 4, i / 4)).
inline std::vector<Vec3> grid(int n) {
  std::vector<Vec3> pos;
  for (int i = 0; i < n; ++i) pos.emplace_back(i % 4, i / 4, 0.0);
  return pos;
}

inline NetConfig lossy(double loss, double duplicate, double delay_max_s) {
  NetConfig net;
  net.loss = loss;
  net.duplicate = duplicate;
  net.delay_max_s = delay_max_s;
  return net;
}

// Let poses spread and the start-up quiet period pass, ask for help, let the group form.
inline void form(SimNet& sim, msg::AgentId requester, std::uint32_t n_min, double settle_s = 1.0) {
  sim.run_for(1.0);
  sim.request_help(requester, n_min);
  sim.run_for(settle_s);
}

// Agents on a line at x = 0, 1, 2, ... (distances are unambiguous).
inline std::vector<Vec3> line(int n, double spacing = 1.0) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(spacing * i, 0.0, 0.0);
  return p;
}

}  // namespace swarm::groups::testing
