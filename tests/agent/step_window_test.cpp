// StepWindow: the agent's short per-source histories keep the newest K steps, as the std::map
// with pruning they replaced did, without allocating per step.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <vector>

#include "swarm/agent/step_window.hpp"
#include "swarm/core/random.hpp"

using swarm::agent::StepWindow;

TEST(StepWindow, KeepsTheNewestKStepsAndDropsAStepOlderThanAllOfThem) {
  StepWindow<int, 3> w;
  for (std::uint64_t s = 1; s <= 5; ++s) *w.put(s) = static_cast<int>(10 * s);
  EXPECT_EQ(w.size(), 3u);
  EXPECT_EQ(w.find(2), nullptr);
  ASSERT_NE(w.find(3), nullptr);
  EXPECT_EQ(*w.find(3), 30);
  EXPECT_EQ(w.newest()->step, 5u);
  EXPECT_EQ(w.put(1), nullptr) << "older than every kept step in a full window";
  ASSERT_NE(w.put(4), nullptr);
  EXPECT_EQ(*w.put(4), 40) << "an existing step's slot is returned as it is";
}

TEST(StepWindow, FindsTheLatestStepAtOrBeforeAndTheNewestMatching) {
  StepWindow<int, 4> w;
  for (std::uint64_t s : {2, 4, 6}) *w.put(s) = static_cast<int>(s);
  EXPECT_EQ(w.at_or_before(1), nullptr);
  EXPECT_EQ(w.at_or_before(5)->step, 4u);
  EXPECT_EQ(w.at_or_before(6)->step, 6u);
  EXPECT_EQ(w.at_or_before(100)->step, 6u);
  EXPECT_EQ(w.newest_where(6, [](int v) { return v > 0; })->step, 4u) << "strictly below";
  EXPECT_EQ(w.newest_where(100, [](int v) { return v < 4; })->step, 2u);
  EXPECT_EQ(w.newest_where(100, [](int v) { return v > 100; }), nullptr);
}

TEST(StepWindow, AReusedSlotIsReportedFreshAndKeepsItsStorage) {
  StepWindow<std::vector<double>, 2> w;
  bool fresh = false;
  w.put(1, &fresh)->assign(100, 1.0);
  EXPECT_TRUE(fresh);
  w.put(1, &fresh);
  EXPECT_FALSE(fresh);
  w.put(2, &fresh)->assign(100, 2.0);
  std::vector<double>* reused = w.put(3, &fresh);  // evicts step 1
  ASSERT_NE(reused, nullptr);
  EXPECT_TRUE(fresh);
  EXPECT_GE(reused->capacity(), 100u) << "the evicted step's vector is handed back for reuse";
  EXPECT_EQ(w.find(1), nullptr);
}

TEST(StepWindow, BehavesAsAMapPrunedToItsNewestEntriesOnRandomSequences) {
  swarm::Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    StepWindow<int, 8> w;
    std::map<std::uint64_t, int> m;
    for (int i = 0; i < 60; ++i) {
      const auto s = static_cast<std::uint64_t>(std::max(0, i - 6 + static_cast<int>(rng.uniform() * 9.0)));
      if (int* slot = w.put(s)) *slot = i;
      m[s] = i;
      while (m.size() > 8) m.erase(m.begin());
      ASSERT_EQ(w.size(), m.size());
      for (const auto& [step, v] : m) {
        ASSERT_NE(w.find(step), nullptr) << "trial " << trial << " step " << step;
        EXPECT_EQ(*w.find(step), v);
      }
      const auto q = static_cast<std::uint64_t>(i);
      const auto it = m.upper_bound(q);
      const auto* e = w.at_or_before(q);
      if (it == m.begin())
        EXPECT_EQ(e, nullptr);
      else {
        ASSERT_NE(e, nullptr);
        EXPECT_EQ(e->step, std::prev(it)->first);
      }
    }
  }
}
