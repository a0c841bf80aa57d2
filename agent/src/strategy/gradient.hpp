#pragma once
// The agent's gradient seeker (shared by the gradient strategy and the individual phase of the
// group-seeking ones): seeded by (seed, id, incarnation), so every life perturbs differently.
#include "strategy/strategy.hpp"
#include "swarm/strategies/gradient.hpp"

namespace swarm::agent::detail {
strategies::GradientSeeker gradient_seeker(const AgentConfig& cfg);
}  // namespace swarm::agent::detail
