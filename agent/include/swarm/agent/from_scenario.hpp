#pragma once
#include "swarm/agent/agent.hpp"
#include "swarm/config/scenario.hpp"

namespace swarm::agent {
// The configuration of agent `id` (0-based) in a scenario; throws scenario::ScenarioError.
AgentConfig config_from_scenario(const scenario::Scenario& s, msg::AgentId id, std::uint32_t incarnation = 0);
}  // namespace swarm::agent
