// Fault plans: validation names the offending key; the JSON form round-trips.
#include <gtest/gtest.h>

#include "swarm/faults/fault.hpp"

using namespace swarm;
using namespace swarm::faults;

namespace {
Fault kill(const std::string& target, msg::Step step) {
  Fault f;
  f.kind = Kind::Kill;
  f.target = target;
  f.at_step = step;
  return f;
}
std::string key_of(const Fault& f, int agents = 5) {
  const auto e = validate(f, agents);
  return e ? (e->key.empty() ? "<item>" : e->key) : "";
}
}  // namespace

TEST(Fault, AKillOfAnExistingAgentAtAStepIsValid) { EXPECT_EQ(key_of(kill("agent-4", 10)), ""); }

TEST(Fault, ATargetOutsideTheRunIsRejectedWithTheRangeOfAgents) {
  const auto e = validate(kill("agent-5", 10), 5);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->key, "target");
  EXPECT_NE(e->message.find("0..4"), std::string::npos) << e->message;
  EXPECT_EQ(key_of(kill("agent-x", 1)), "target");
  EXPECT_EQ(key_of(kill("", 1)), "target");
  EXPECT_EQ(key_of(kill("group_estimator", 1)), "");
  EXPECT_EQ(key_of(kill("field_service", 1)), "");
}

TEST(Fault, NeedsExactlyOneOfStepAndTime) {
  Fault f = kill("agent-1", 3);
  f.at_time_s = 2.0;
  EXPECT_EQ(key_of(f), "<item>");
  f.at_step.reset();
  EXPECT_EQ(key_of(f), "");
  f.at_time_s.reset();
  EXPECT_EQ(key_of(f), "<item>");
}

TEST(Fault, TheFieldServiceCannotBeRestartedAndOnlyAgentsCanBeSkewed) {
  Fault f = kill("field_service", 3);
  f.kind = Kind::Restart;
  EXPECT_EQ(key_of(f), "target");
  f.target = "recorder";
  EXPECT_EQ(key_of(f), "");
  f.kind = Kind::Skew;
  EXPECT_EQ(key_of(f), "target");
  f.target = "agent-0";
  f.offset_s = 1e9;
  EXPECT_EQ(key_of(f), "offset_s");
}

TEST(Fault, ADropNeedsAFaultableTopicAFractionAndOneWindow) {
  Fault f;
  f.kind = Kind::Drop;
  f.at_step = 50;
  f.topic = "measurement";
  f.fraction = 0.2;
  f.steps = 100;
  EXPECT_EQ(key_of(f), "");
  f.topic = "swarm/event";
  EXPECT_EQ(key_of(f), "topic");
  f.topic = "swarm/reading";
  f.fraction = 0.0;
  EXPECT_EQ(key_of(f), "fraction");
  f.fraction = 1.0;
  f.duration_s = 2.0;  // both windows
  EXPECT_EQ(key_of(f), "steps");
  f.steps.reset();
  EXPECT_EQ(key_of(f), "");
  f.duration_s = 0.0;  // neither
  EXPECT_EQ(key_of(f), "steps");
}

TEST(Fault, APartitionNeedsAgentsOnBothSides) {
  Fault f;
  f.kind = Kind::Partition;
  f.at_step = 5;
  f.steps = 50;
  f.agents = {0, 1};
  EXPECT_EQ(key_of(f, 4), "");
  f.agents = {0, 1, 2, 3};
  EXPECT_EQ(key_of(f, 4), "agents");
  f.agents = {0, 0};
  EXPECT_EQ(key_of(f, 4), "agents");
  f.agents = {7};
  EXPECT_EQ(key_of(f, 4), "agents");
  f.agents = {};
  EXPECT_EQ(key_of(f, 4), "agents");
}

TEST(Fault, APartitionIsCutAtTheTransportOrTheNetworkLayerAndTheLayerRoundTrips) {
  Fault f;
  f.kind = Kind::Partition;
  f.at_step = 5;
  f.steps = 50;
  f.agents = {0};
  EXPECT_EQ(f.layer, "transport");
  f.layer = "network";
  EXPECT_EQ(key_of(f, 3), "");
  EXPECT_NE(describe(f).find("network"), std::string::npos) << describe(f);
  const Fault back = fault_from_json(to_json(f));
  EXPECT_EQ(back.layer, "network");
  f.layer = "wire";
  EXPECT_EQ(key_of(f, 3), "layer");
  // A kill has no layer.
  EXPECT_THROW(
      fault_from_json(nlohmann::json{{"kind", "kill"}, {"step", 1}, {"target", "agent-0"}, {"layer", "network"}}),
      std::invalid_argument);
}

TEST(Fault, ANetworkDropNamesTheProcessWhosePacketsItDropsNotATopic) {
  Fault f;
  f.kind = Kind::Drop;
  f.at_step = 5;
  f.steps = 10;
  f.fraction = 0.3;
  f.layer = "network";
  f.target = "agent-1";
  EXPECT_EQ(key_of(f, 3), "");
  const Fault back = fault_from_json(to_json(f));
  EXPECT_EQ(back.layer, "network");
  EXPECT_EQ(back.target, "agent-1");
  EXPECT_NE(describe(f).find("agent-1's packets"), std::string::npos) << describe(f);
  f.topic = "swarm/reading";
  EXPECT_EQ(key_of(f, 3), "topic");
  f.topic.clear();
  f.target = "agent-7";
  EXPECT_EQ(key_of(f, 3), "target");
  f.target = "group_member";
  EXPECT_EQ(key_of(f, 3), "target");
  // At the transport layer a drop names a topic, not a target.
  f.layer = "transport";
  f.target = "agent-1";
  f.topic = "swarm/reading";
  EXPECT_EQ(key_of(f, 3), "target");
}

TEST(Fault, TopicsAreNormalisedToTheirFullNames) {
  EXPECT_EQ(normalize_topic("reading"), "swarm/reading");
  EXPECT_EQ(normalize_topic("group/msg"), "swarm/group/msg");
  EXPECT_EQ(normalize_topic("swarm/measurement"), "swarm/measurement");
  EXPECT_EQ(normalize_topic("clock"), "");
  EXPECT_EQ(normalize_topic("swarm/event"), "");
}

TEST(Fault, TheJsonFormRoundTripsEveryKind) {
  for (const auto& name : kind_names()) {
    Fault f;
    f.kind = *kind_from_string(name);
    f.at_time_s = 1.5;
    f.target = "agent-2";
    f.topic = "swarm/reading";
    f.fraction = 0.25;
    f.delay_ms = 40;
    f.agents = {1, 2};
    f.offset_s = -0.75;
    f.duration_s = 3;
    f.after_s = 0.2;
    const Fault g = fault_from_json(to_json(f));
    EXPECT_EQ(to_json(g), to_json(f)) << name;
    EXPECT_EQ(describe(g), describe(f));
  }
}

TEST(Fault, MalformedJsonNamesTheKey) {
  try {
    (void)fault_from_json({{"kind", "kill"}, {"step", -3}, {"target", "agent-1"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos) << e.what();
  }
  try {
    (void)fault_from_json({{"kind", "kill"}, {"fraction", 0.5}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fraction"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)fault_from_json({{"kind", "explode"}}), std::invalid_argument);
}

TEST(Fault, DescribeSaysWhatWhenAndForHowLong) {
  Fault f;
  f.kind = Kind::Drop;
  f.topic = "swarm/measurement";
  f.fraction = 0.2;
  f.steps = 100;
  f.at_step = 50;
  EXPECT_EQ(describe(f), "drop 20% of swarm/measurement for 100 steps at step 50");
  EXPECT_EQ(describe(kill("agent-3", 40)), "kill agent-3 at step 40");
}
