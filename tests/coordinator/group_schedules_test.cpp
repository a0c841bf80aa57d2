// Thousands of seeded fault schedules (default suite). Safety after every event, liveness and
// agreement at the end. A failing seed is printed; replay it with SWARM_GROUPS_SEED=<seed>.
#include <gtest/gtest.h>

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
  for (long s = 0; s < count; ++s) {
    const auto r = run_schedule(static_cast<std::uint64_t>(s));
    requests += r.requests;
    committed += r.committed;
    refused += r.refused;
    busy += r.refused_busy;
    few += r.refused_too_few;
    tmo += r.refused_timeout;
    messages += r.messages;
    if (!r.ok) {
      ++failures;
      ADD_FAILURE() << "seed " << s << " failed (replay: SWARM_GROUPS_SEED=" << s
                    << "): " << r.failure << "\n" << r.summary;
      if (failures >= 5) break;
    }
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << count << " schedules in " << secs << " s: " << requests << " requests, "
            << committed << " committed, " << refused << " refused (" << busy
            << " asked while busy, " << few << " too few free agents, " << tmo
            << " timed out), " << messages
            << " messages\n";
  EXPECT_GT(committed, 0u);
}

}  // namespace
}  // namespace swarm::groups::testing
