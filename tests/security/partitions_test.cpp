// Secure mode's partitions (dds/entity.hpp): which process a writer's partition stands for.
#include <gtest/gtest.h>

#include "swarm/dds/topics.hpp"
#include "swarm/scenario/scenario.hpp"

using namespace swarm;

TEST(SecurePartitions, AnAgentWritesInItsOwnPartitionAndEveryOtherProcessInOneNamedAfterIt) {
  EXPECT_EQ(dds::process_partition("agent-3"), "agent.3");
  EXPECT_EQ(dds::process_partition("agent-3"), dds::agent_partition(3));
  EXPECT_EQ(dds::process_partition("field_service"), "field_service");
  EXPECT_EQ(dds::partition_identity("agent.3"), "agent-3");
  EXPECT_EQ(dds::partition_identity("launcher"), "launcher");
}

TEST(SecurePartitions, OnlyAnAgentsOwnPartitionNamesAnAgent) {
  EXPECT_EQ(dds::partition_agent("agent.0"), 0u);
  EXPECT_EQ(dds::partition_agent("agent.4294967295"), 4294967295u);
  EXPECT_FALSE(dds::partition_agent("agent.4294967296"));
  EXPECT_FALSE(dds::partition_agent("agent.*"));
  EXPECT_FALSE(dds::partition_agent("agent."));
  EXPECT_FALSE(dds::partition_agent("agent.1x"));
  EXPECT_FALSE(dds::partition_agent("field_service"));
  EXPECT_FALSE(dds::partition_agent(""));
}

TEST(SecurePartitions, ASecureParticipantNeedsTheIdentityOfItsProcess) {
  dds::ParticipantOptions po;
  po.security = dds::Security::secure;
  EXPECT_THROW(dds::Participant p(po), std::invalid_argument);
}

TEST(SecureScenario, TheSecuritySwitchIsPlainByDefaultAndAnythingButPlainOrSecureIsRefused) {
  const std::string base =
      "field: {kind: bowl, center: [10, 10], weights: [1, 2]}\nagents: {count: 2, region: {min: [0, 0], max: [1, 1]}}\n";
  EXPECT_EQ(scenario::parse_scenario(base, "plain.yaml").security, scenario::Security::plain);
  EXPECT_EQ(scenario::parse_scenario(base + "security: secure\n", "secure.yaml").security, scenario::Security::secure);
  EXPECT_THROW((void)scenario::parse_scenario(base + "security: encrypted\n", "bad.yaml"), scenario::ScenarioError);
}
