#pragma once
// One strategy of the agent (private to swarm_agent). AgentLogic owns an AgentCore and one
// AgentStrategy made from AgentConfig::strategy by the registry (registry.cpp): each strategy is
// a class in its own file here, and a new one is a new file, an enumerator of agent::Strategy and
// one row of the registry.
//
// AgentLogic::advance(k) runs a step as: the gate (when uses_peers(), unless forced), begin()
// once the gate is open, step() until it gives the move, then the core's finish_step. begin()
// and step() return false while they wait (they have named what for); the shell calls again.
#include <cstdint>
#include <memory>
#include <optional>

#include "strategy/core.hpp"
#include "swarm/agent/agent.hpp"

namespace swarm::agent::detail {

class AgentStrategy {
 public:
  explicit AgentStrategy(AgentCore& core) : core_(core) {}
  virtual ~AgentStrategy() = default;
  AgentStrategy(const AgentStrategy&) = delete;
  AgentStrategy& operator=(const AgentStrategy&) = delete;

  // Whether a step waits for the peers' data of step k-1 (the gate).
  virtual bool uses_peers() const { return true; }
  // An own reading that passed the core's checks (this agent and life, not dropped, finite,
  // newer than the last); the strategy keeps what it needs (core_.keep, core_.queue_measurement).
  virtual void on_reading(const msg::Reading& r) = 0;
  virtual void on_group_estimate(const msg::GroupEstimate&) {}
  // After the core has taken the service's new view (core_.membership).
  virtual void on_membership(const Membership&) {}
  // This agent's pose of step s said Requesting (the gate lets a lower id go first).
  virtual bool requested_at(msg::Step) const { return false; }
  // Once per step, when the gate has opened.
  virtual bool begin(msg::Step, bool /*force*/, Progress&) { return true; }
  // The step's decision: the wanted move (or core_.place_at), false while waiting.
  virtual bool step(msg::Step k, bool force, Progress& pr, Vec3& move) = 0;
  // The group id the step's pose carries.
  virtual msg::GroupId pose_group() const { return 0; }
  virtual std::optional<Vec3> last_gradient() const { return std::nullopt; }
  virtual std::uint32_t last_n_min() const { return 0; }

 protected:
  AgentCore& core_;
};

// The strategy AgentConfig::strategy names (throws std::invalid_argument on a bad configuration).
std::unique_ptr<AgentStrategy> make_strategy(AgentCore& core);
// Its name (agent::to_string).
const char* strategy_name(Strategy s);

}  // namespace swarm::agent::detail
