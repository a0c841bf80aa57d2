// The registry of the agent's strategies: AgentConfig::strategy -> its class. Each strategy's
// file defines its factory; a new strategy is a new file, an enumerator of agent::Strategy, its
// factory's declaration and one row of kStrategies.
#include <stdexcept>

#include "strategy/strategy.hpp"

namespace swarm::agent::detail {

std::unique_ptr<AgentStrategy> make_gradient(AgentCore&);     // gradient.cpp
std::unique_ptr<AgentStrategy> make_switching(AgentCore&);    // switching.cpp
std::unique_ptr<AgentStrategy> make_cooperative(AgentCore&);  // cooperative.cpp
std::unique_ptr<AgentStrategy> make_fish(AgentCore&);         // fish.cpp
std::unique_ptr<AgentStrategy> make_tracking(AgentCore&);     // tracking.cpp
std::unique_ptr<AgentStrategy> make_surface(AgentCore&);      // surface.cpp

namespace {
struct Registration {
  Strategy kind;
  const char* name;
  std::unique_ptr<AgentStrategy> (*make)(AgentCore&);
};

constexpr Registration kStrategies[] = {
    {Strategy::Gradient, "gradient", make_gradient},          {Strategy::Switching, "switching", make_switching},
    {Strategy::Cooperative, "cooperative", make_cooperative}, {Strategy::Fish, "fish", make_fish},
    {Strategy::Tracking, "tracking", make_tracking},          {Strategy::Surface, "surface", make_surface},
};

const Registration* find(Strategy s) {
  for (const Registration& r : kStrategies)
    if (r.kind == s) return &r;
  return nullptr;
}
}  // namespace

std::unique_ptr<AgentStrategy> make_strategy(AgentCore& core) {
  const Registration* r = find(core.cfg.strategy);
  if (!r) throw std::invalid_argument("AgentConfig.strategy is not a registered strategy");
  return r->make(core);
}

const char* strategy_name(Strategy s) {
  const Registration* r = find(s);
  return r ? r->name : "?";
}

}  // namespace swarm::agent::detail
