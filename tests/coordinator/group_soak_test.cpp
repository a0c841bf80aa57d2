// Many more seeded fault schedules (label soak). SWARM_SOAK_SCHEDULES (default 20000) schedules
// starting at SWARM_SOAK_FIRST_SEED (default 1000000, disjoint from the unit suite's seeds).
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>

#include "schedule.hpp"

namespace swarm::groups::testing {
namespace {

TEST(CoordinatorSoak, SafetyAndLivenessHoldOnManyMoreSeededSchedules) {
  const long count = env_long("SWARM_SOAK_SCHEDULES", 20000);
  const long first = env_long("SWARM_SOAK_FIRST_SEED", 1000000);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t failures = 0, committed = 0, refused = 0;
  for (long s = first; s < first + count; ++s) {
    const auto r = run_schedule(static_cast<std::uint64_t>(s));
    committed += r.committed;
    refused += r.refused;
    if (!r.ok) {
      ++failures;
      ADD_FAILURE() << "seed " << s << " failed (replay: SWARM_GROUPS_SEED=" << s << "): " << r.failure << "\n"
                    << r.summary;
      if (failures >= 10) break;
    }
  }
  std::cout << count << " soak schedules in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s: " << committed
            << " committed, " << refused << " refused\n";
}

}  // namespace
}  // namespace swarm::groups::testing
