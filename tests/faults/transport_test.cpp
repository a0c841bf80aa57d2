// Transport rules: deterministic drops at the requested rate, delays, and partitions that cut
// exactly the traffic between the two sides.
#include <gtest/gtest.h>

#include "swarm/faults/transport.hpp"

using namespace swarm;
using namespace swarm::faults;

namespace {
Fault drop(double fraction, msg::Step steps) {
  Fault f;
  f.kind = Kind::Drop;
  f.at_step = 50;
  f.topic = "swarm/reading";
  f.fraction = fraction;
  f.steps = steps;
  return f;
}
SampleInfo sample(const char* topic, msg::AgentId sender, msg::Step step, double now = 0.0) {
  return SampleInfo{topic, sender, step, 0, now};
}
}  // namespace

TEST(Transport, ADropRemovesAboutItsFractionOnlyInsideItsWindow) {
  ProcessFaults pf;
  pf.seed = 42;
  pf.rules = rules_for(drop(0.2, 100), 0, "field_service", 5, 50, 0.0);
  ASSERT_EQ(pf.rules.size(), 1u);
  int dropped = 0, outside = 0, total = 0;
  for (msg::AgentId a = 0; a < 5; ++a)
    for (msg::Step k = 0; k < 300; ++k) {
      const bool d = on_write(pf, sample("swarm/reading", a, k)).drop;
      if (k >= 50 && k < 150) {
        ++total;
        dropped += d;
      } else {
        outside += d;
      }
    }
  EXPECT_EQ(outside, 0);
  // 500 draws at p = 0.2: mean 100, sd ~ 8.9; a 4-sigma band.
  EXPECT_GT(dropped, 64);
  EXPECT_LT(dropped, 136);
  EXPECT_FALSE(on_write(pf, sample("swarm/measurement", 1, 60)).drop) << "another topic";
}

TEST(Transport, DropDecisionsAreAFunctionOfTheSampleAndTheSeed) {
  ProcessFaults a, b;
  a.seed = b.seed = 7;
  a.rules = b.rules = rules_for(drop(0.5, 100), 3, "agent-1", 4, 50, 0.0);
  int differ_seed = 0;
  ProcessFaults c = a;
  c.seed = 8;
  for (msg::Step k = 50; k < 150; ++k) {
    EXPECT_EQ(on_write(a, sample("swarm/reading", 2, k)).drop, on_write(b, sample("swarm/reading", 2, k)).drop);
    differ_seed += on_write(a, sample("swarm/reading", 2, k)).drop != on_write(c, sample("swarm/reading", 2, k)).drop;
  }
  EXPECT_GT(differ_seed, 20);
}

TEST(Transport, AFullDropDropsEverySampleAndAStepWindowIgnoresSamplesWithoutAStep) {
  ProcessFaults pf;
  pf.rules = rules_for(drop(1.0, 10), 0, "agent-0", 3, 50, 0.0);
  for (msg::Step k = 50; k < 60; ++k) EXPECT_TRUE(on_write(pf, sample("swarm/reading", 0, k)).drop);
  SampleInfo no_step{"swarm/reading", 0, std::nullopt, 0, 0.0};
  EXPECT_FALSE(on_write(pf, no_step).drop);
}

TEST(Transport, ADurationWindowUsesTheWallClock) {
  Fault f = drop(1.0, 0);
  f.steps.reset();
  f.duration_s = 2.0;
  ProcessFaults pf;
  pf.rules = rules_for(f, 0, "field_service", 3, 0, 1000.0);
  EXPECT_FALSE(on_write(pf, sample("swarm/reading", 0, 1, 999.9)).drop);
  EXPECT_TRUE(on_write(pf, sample("swarm/reading", 0, 1, 1000.0)).drop);
  EXPECT_TRUE(on_write(pf, sample("swarm/reading", 0, 1, 1001.9)).drop);
  EXPECT_FALSE(on_write(pf, sample("swarm/reading", 0, 1, 1002.0)).drop);
}

TEST(Transport, ADelayHoldsSamplesOfItsTopic) {
  Fault f = drop(1.0, 20);
  f.kind = Kind::Delay;
  f.topic = "swarm/measurement";
  f.delay_ms = 150;
  ProcessFaults pf;
  pf.rules = rules_for(f, 1, "agent-2", 3, 10, 0.0);
  const Decision d = on_write(pf, sample("swarm/measurement", 2, 15));
  EXPECT_FALSE(d.drop);
  EXPECT_DOUBLE_EQ(d.delay_ms, 150.0);
  EXPECT_EQ(on_write(pf, sample("swarm/measurement", 2, 30)).delay_ms, 0.0);
}

TEST(Transport, ANetworkLayerPartitionLeavesTheTransportAlone) {
  Fault f;
  f.kind = Kind::Partition;
  f.at_step = 5;
  f.steps = 10;
  f.agents = {0};
  f.layer = "network";
  for (const std::string p : {"agent-0", "agent-1", "field_service"})
    EXPECT_TRUE(rules_for(f, 0, p, 3, 5, 0.0).empty()) << p;
}

TEST(Transport, APartitionCutsExactlyTheTrafficBetweenTheTwoSides) {
  Fault f;
  f.kind = Kind::Partition;
  f.at_step = 5;
  f.steps = 50;
  f.agents = {0, 1};
  const int n = 5;
  for (int self = 0; self < n; ++self) {
    ProcessFaults pf;
    pf.rules = rules_for(f, 0, "agent-" + std::to_string(self), n, 5, 0.0);
    ASSERT_EQ(pf.rules.size(), 1u);
    for (int from = 0; from < n; ++from) {
      const bool cut = (self <= 1) != (from <= 1);
      for (const auto& topic : partition_topics())
        EXPECT_EQ(ignore_on_read(pf, sample(topic.c_str(), from, 20)), cut) << self << " <- " << from << " " << topic;
      EXPECT_FALSE(ignore_on_read(pf, sample("swarm/group/msg", from, 55))) << "healed at step 55";
      EXPECT_FALSE(ignore_on_read(pf, sample("swarm/pose", from, 20))) << "poses pass (the lock-step barrier)";
      EXPECT_FALSE(ignore_on_read(pf, sample("swarm/reading", from, 20))) << "the world is not partitioned";
    }
  }
  EXPECT_TRUE(rules_for(f, 0, "field_service", n, 5, 0.0).empty());
  EXPECT_TRUE(rules_for(f, 0, "recorder", n, 5, 0.0).empty());
}

TEST(Transport, TheProcessFileRoundTrips) {
  ProcessFaults pf;
  pf.seed = 9;
  pf.clock_offset_s = 1.25;
  pf.rules = rules_for(drop(0.3, 7), 4, "agent-1", 3, 50, 0.0);
  Fault p;
  p.kind = Kind::Partition;
  p.agents = {2};
  p.duration_s = 3;
  p.at_time_s = 0;
  for (auto& r : rules_for(p, 5, "agent-1", 3, 0, 100.0)) pf.rules.push_back(r);
  const ProcessFaults q = process_faults_from_json(to_json(pf));
  EXPECT_EQ(to_json(q), to_json(pf));
  EXPECT_THROW((void)process_faults_from_json({{"rules", {{{"id", 1}, {"action", "boom"}, {"topics", {"x"}}}}}}),
               std::invalid_argument);
}
