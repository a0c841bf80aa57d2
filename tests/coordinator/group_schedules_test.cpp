// Thousands of seeded fault schedules (default suite). Safety after every event, liveness and
// agreement at the end. A failing seed is printed; replay it with SWARM_GROUPS_SEED=<seed>.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>

#include "schedule.hpp"

namespace swarm::groups::testing {
namespace {

TEST(GroupSchedules, SafetyAndLivenessHoldOnThousandsOfSeededSchedules) {
  const long replay = env_long("SWARM_GROUPS_SEED", -1);
  if (replay >= 0) {
    const auto r = run_schedule(static_cast<std::uint64_t>(replay), true);
    std::cout << r.summary;
    EXPECT_TRUE(r.ok) << "seed " << replay << ": " << r.failure;
    return;
  }
  const long count = env_long("SWARM_GROUPS_SCHEDULES", 3000);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t requests = 0, committed = 0, refused = 0, failures = 0, busy = 0, few = 0, tmo = 0;
  std::uint64_t messages = 0;
  std::array<std::size_t, 10> kinds{};
  for (long s = 0; s < count; ++s) {
    const auto r = run_schedule(static_cast<std::uint64_t>(s));
    for (std::size_t k = 0; k < kinds.size(); ++k) kinds[k] += r.kinds[k];
    requests += r.requests;
    committed += r.committed;
    refused += r.refused;
    busy += r.refused_busy;
    few += r.refused_too_few;
    tmo += r.refused_timeout;
    messages += r.messages;
    if (!r.ok) {
      ++failures;
      ADD_FAILURE() << "seed " << s << " failed (replay: SWARM_GROUPS_SEED=" << s << "): " << r.failure << "\n"
                    << r.summary;
      if (failures >= 5) break;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << count << " schedules in " << secs << " s: " << requests << " requests, " << committed << " committed, "
            << refused << " refused (" << busy << " asked while busy, " << few << " too few free agents, " << tmo
            << " timed out), " << messages << " messages\nevents:";
  for (std::size_t k = 0; k < kinds.size(); ++k)
    std::cout << " " << to_string(static_cast<GroupEvent::Kind>(k)) << "=" << kinds[k];
  std::cout << "\n";
  EXPECT_GT(committed, 0u);
  // every path of the protocol is exercised
  for (std::size_t k = 0; k < kinds.size(); ++k)
    EXPECT_GT(kinds[k], 0u) << to_string(static_cast<GroupEvent::Kind>(k)) << " never happened";
}

}  // namespace
}  // namespace swarm::groups::testing

namespace swarm::groups::testing {
namespace {

// Liveness with enough agents: no crashes, a lossy network, 1-3 concurrent requests whose N_min
// add up to at most the swarm: every request must commit with exactly its N_min members.
TEST(GroupSchedules, WithEnoughFreeAgentsEveryConcurrentRequestGetsItsNmin) {
  const long count = env_long("SWARM_GROUPS_SCHEDULES", 3000) / 10;
  const long replay = env_long("SWARM_GROUPS_SEED", -1);  // replay one with a trace
  int failures = 0;
  for (long seed = replay >= 0 ? replay : 0; seed < (replay >= 0 ? replay + 1 : count) && failures < 5; ++seed) {
    Rng rng(derive_seed(static_cast<std::uint64_t>(seed), {2}));
    std::vector<Vec3> pos;
    for (int i = 0; i < 12; ++i) pos.emplace_back(rng.uniform(0, 10), rng.uniform(0, 10), 0.0);
    NetConfig net;
    net.loss = rng.uniform(0.0, 0.3);
    net.duplicate = rng.uniform(0.0, 0.1);
    net.delay_max_s = rng.uniform(0.001, 0.08);
    SimNet sim(static_cast<std::uint64_t>(seed), Config{}, pos, net);
    sim.trace_enabled = replay >= 0;
    std::string violation;
    sim.after_event = [&](const std::string& what) {
      if (violation.empty()) {
        const auto v = sim.safety_violation();
        if (!v.empty()) violation = "after '" + what + "': " + v;
      }
    };
    sim.run_for(1.0);
    const int k = 1 + static_cast<int>(rng() % 3);
    std::uint32_t total = 0;
    std::vector<msg::AgentId> askers;
    while (static_cast<int>(askers.size()) < k) {
      const auto a = static_cast<msg::AgentId>(1 + rng() % 12);
      if (std::count(askers.begin(), askers.end(), a)) continue;
      askers.push_back(a);
    }
    for (auto a : askers) {
      const std::uint32_t n_min = 3 + static_cast<std::uint32_t>(rng() % 2);
      if (total + n_min > 12) break;
      if (sim.agent(a)->role() != Role::Free) continue;  // already recruited by an earlier one
      total += n_min;
      sim.request_help(a, n_min, "liveness");
      if (rng.uniform() < 0.5) sim.run_for(rng.uniform(0.0, 0.3));  // staggered or at once
    }
    sim.run_for(Config{}.request_timeout_s + 1.0);
    bool ok = violation.empty();
    std::string why = violation;
    for (const auto& r : sim.requests()) {
      if (!r.ended || !r.committed || r.members.size() != r.n_min) {
        ok = false;
        why += " request of " + std::to_string(r.agent) + " (n_min " + std::to_string(r.n_min) + "): " +
               (r.ended ? (r.committed ? "committed " + std::to_string(r.members.size()) : "refused") : "open") + " " +
               r.reason + ";";
      }
    }
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "seed " << seed << " (loss " << net.loss << "): " << why
                    << " (replay: SWARM_GROUPS_SEED=" << seed << ")";
    }
    for (const auto& line : sim.trace) std::cout << line << "\n";
  }
}

}  // namespace
}  // namespace swarm::groups::testing
