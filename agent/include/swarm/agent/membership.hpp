#pragma once
// What a GroupMember (the group-formation protocol beside the logic) tells AgentLogic, as one
// value: used the same way by the DDS shell (agent/main.cpp) and the in-process simulation.
#include "swarm/agent/agent.hpp"
#include "swarm/groups/group_member.hpp"

namespace swarm::agent {

// The member's role and, when it is in a group, the group's view (members, estimator = the
// protocol's leader). refused / refusal: the count and last reason of this agent's refused
// requests (from the Refused events the caller drained).
Membership membership_of(const groups::GroupMember& m, std::uint64_t refused, const std::string& refusal);
// The same into an existing object (reusing its storage: the in-process run asks every round).
void assign_membership(Membership& out, const groups::GroupMember& m, std::uint64_t refused,
                       const std::string& refusal);

// Protocol configuration for an agent (observable minimum 3 in 2D, 4 in 3D, and 2 for bearings-only
// tracking, whose pairs fix the target (Sec. 6.4.3.1); in lock-step runs the protocol's time is the
// world step's, step_s = agent.dt, and the requester waits longer for the candidates it chose,
// preferred_timeout_s).
groups::Config group_config(const AgentConfig& agent, bool lockstep);

}  // namespace swarm::agent
