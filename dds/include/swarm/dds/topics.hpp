#pragma once
// The topic table: every swarm message type, its DDS topic name and its QoS.
// Why each QoS is what it is: docs/ARCHITECTURE.md, "Topics and QoS".
#include "swarm/dds/entity.hpp"
#include "swarm/messages.hpp"

namespace swarm::dds {

#define SWARM_DDS_TOPIC(Type, TopicName)           \
  template <>                                      \
  struct Topic<msg::Type> {                        \
    static constexpr const char* name = TopicName; \
    static const dds_qos_t* qos();                 \
  };

SWARM_DDS_TOPIC(Pose, "swarm/pose")
SWARM_DDS_TOPIC(Reading, "swarm/reading")
SWARM_DDS_TOPIC(Measurement, "swarm/measurement")
SWARM_DDS_TOPIC(Clock, "swarm/clock")
SWARM_DDS_TOPIC(GroupMessage, "swarm/group/msg")
SWARM_DDS_TOPIC(GroupState, "swarm/group/state")
SWARM_DDS_TOPIC(GroupEstimate, "swarm/group/estimate")
SWARM_DDS_TOPIC(SwitchRequest, "swarm/switch")
SWARM_DDS_TOPIC(Event, "swarm/event")
SWARM_DDS_TOPIC(TargetState, "swarm/target")
SWARM_DDS_TOPIC(PublisherReport, "swarm/report")

#undef SWARM_DDS_TOPIC

// An agent's pose at a lower rate (groups::PresenceSchedule says when), for peers that only need
// to know where everyone is: the group service of a gradient agent picks its nearest free agents
// from it. Readers of every step's pose (the field service, the recorder, cooperating peers) read
// swarm/pose. With 128 agents, every agent taking 127 poses a step would be most of a run's
// traffic (README "Performance" (d)). Not recorded: its samples are copies of poses the recorder has.
struct PresenceTopic {
  static constexpr const char* name = "swarm/presence";
  static constexpr bool presence = true;  // its ingress check: wire::check_presence
  static const dds_qos_t* qos();
};

}  // namespace swarm::dds

namespace swarm::dds {
// The partition one agent's readings travel in, so that each agent receives only its own.
inline std::string agent_partition(msg::AgentId id) { return "agent." + std::to_string(id); }
inline constexpr const char* kAllAgentsPartition = "agent.*";
}  // namespace swarm::dds
