#include "swarm/agent/from_scenario.hpp"

#include "swarm/field/field.hpp"

namespace swarm::agent {

AgentConfig config_from_scenario(const scenario::Scenario& s, msg::AgentId id, std::uint32_t incarnation) {
  if (id >= static_cast<msg::AgentId>(s.agents.count))
    throw scenario::ScenarioError(s.source_path, 0, "--id",
                                  "agent id " + std::to_string(id) + " is outside 0.." +
                                      std::to_string(s.agents.count - 1));
  if (s.strategy.type != "gradient")
    throw scenario::ScenarioError(s.source_path, 0, "strategy.type",
                                  "'" + s.strategy.type +
                                      "' is validated but not yet run by swarm-agent, which runs 'gradient' "
                                      "(individual gradient seeking, eq. (49)-(52)); the strategy exists in "
                                      "swarm_strategies and runs in its in-process driver");
  AgentConfig c;
  c.id = id;
  c.incarnation = incarnation;
  c.start = scenario::start_positions(s, s.agents.count)[id];
  c.dims = field::make_field(s.world.field)->dims();
  c.max_step = s.agents.max_step;
  c.motion = s.agents.motion == "unicycle" ? Motion::Unicycle : Motion::SingleIntegrator;
  c.max_turn_rate = s.agents.max_turn_rate;
  c.dt = s.clock.dt;
  c.gradient.step = s.strategy.gradient.step;
  c.gradient.perturbation = s.strategy.gradient.perturbation;
  c.seed = s.seed;
  return c;
}

}  // namespace swarm::agent
