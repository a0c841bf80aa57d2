#include "swarm/agent/from_scenario.hpp"

#include "swarm/field/field.hpp"
#include "swarm/tracking/episode.hpp"

namespace swarm::agent {
namespace {

SwitchingConfig switching_config(const scenario::SwitchingParams& sp) {
  SwitchingConfig c;
  c.razumikhin = strategies::RazumikhinParams{sp.memory, sp.rho, sp.epsilon, sp.z_min, sp.simplified};
  c.switch_back = sp.switch_back;
  c.snr.memory = sp.snr_memory;
  c.snr.r_c = sp.r_c;
  c.snr.mu = sp.mu;
  c.group.filter = sp.filter == scenario::Filter::hinf ? strategies::FilterKind::Hinf : strategies::FilterKind::Kalman;
  c.group.gamma = sp.gamma;
  c.group.q = sp.q;
  c.group.w = sp.w;
  c.group.v = sp.v;
  c.group.p0 = sp.p0;
  c.group.radius = sp.radius;
  c.group.step = sp.step;
  c.group.formation_gain = sp.formation_gain;
  c.nmin_all = sp.nmin.variant == scenario::NminVariant::all;
  c.sizing.variant =
      sp.nmin.variant == scenario::NminVariant::exact ? core::NminVariant::Exact : core::NminVariant::Thesis;
  c.sizing.p = sp.nmin.p;
  c.sizing.epsilon = sp.nmin.epsilon;
  c.sizing.m = sp.nmin.m;
  c.sizing.estimator = sp.nmin.estimator == scenario::NminNoise::sample ? core::NoiseEstimator::SampleVariance
                                                                        : core::NoiseEstimator::Detrended;
  c.sizing.radius = sp.radius;
  c.sizing.slope_window = sp.memory + 1;
  switch (sp.nmin.delta_z) {
    case scenario::NminDeltaZ::step_gradient: c.sizing.delta_z = core::DeltaZEstimate::StepTimesGradient; break;
    case scenario::NminDeltaZ::reading_difference: c.sizing.delta_z = core::DeltaZEstimate::ReadingDifference; break;
    case scenario::NminDeltaZ::difference_rms: c.sizing.delta_z = core::DeltaZEstimate::DifferenceRms; break;
  }
  c.request_delay = sp.request_delay;
  c.one_group = sp.groups == scenario::Groups::one;
  return c;
}

strategies::FishParams fish_config(const scenario::StrategySpec& s) {
  strategies::FishParams p;
  const auto& f = s.fish;
  p.design = s.type == scenario::StrategyType::fish_two     ? strategies::FishDesign::TwoAgent
             : s.type == scenario::StrategyType::fish_rigid ? strategies::FishDesign::Rigid
                                                            : strategies::FishDesign::NonRigid;
  p.k = f.k;
  p.c = f.c;
  p.kp = f.kp;
  p.kd = f.kd;
  p.spacing = f.spacing;
  p.epsilon1 = f.epsilon1;
  p.epsilon_back = f.epsilon_back;
  p.y_offset = f.y_offset;
  p.max_speed = f.max_speed;
  return p;
}

}  // namespace

AgentConfig config_from_scenario(const scenario::Scenario& s, msg::AgentId id, std::uint32_t incarnation) {
  if (id >= static_cast<msg::AgentId>(s.agents.count))
    throw scenario::ScenarioError(
        s.source_path, 0, "--id",
        "agent id " + std::to_string(id) + " is outside 0.." + std::to_string(s.agents.count - 1));
  AgentConfig c;
  using T = scenario::StrategyType;
  const std::string type = to_string(s.strategy.type);
  switch (s.strategy.type) {
    case T::gradient: c.strategy = Strategy::Gradient; break;
    case T::switching: c.strategy = Strategy::Switching; break;
    case T::cooperative: c.strategy = Strategy::Cooperative; break;
    case T::fish_two:
    case T::fish_nonrigid:
    case T::fish_rigid: c.strategy = Strategy::Fish; break;
    case T::track_bearing: c.strategy = Strategy::Tracking; break;
    case T::surface_curve: c.strategy = Strategy::Surface; break;
  }
  c.id = id;
  c.incarnation = incarnation;
  c.start = scenario::start_positions(s, s.agents.count)[id];
  c.dims = field::make_field(s.world.field)->dims();
  c.agent_count = s.agents.count;
  if (c.strategy != Strategy::Gradient && c.strategy != Strategy::Surface && c.dims != 2)
    throw scenario::ScenarioError(s.source_path, 0, "strategy.type",
                                  "'" + type + "' runs on 2D fields; this field is 3D");
  if (s.strategy.type == T::fish_two && s.agents.count != 2)
    throw scenario::ScenarioError(s.source_path, 0, "agents.count", "fish_two needs exactly 2 agents");
  if ((c.strategy == Strategy::Cooperative || c.strategy == Strategy::Switching) && s.agents.count < 3)
    throw scenario::ScenarioError(s.source_path, 0, "agents.count",
                                  "'" + type + "' needs at least 3 agents ([z, grad z] observable in 2D)");
  c.max_step = s.agents.max_step;
  c.motion = s.agents.motion == scenario::Motion::unicycle ? Motion::Unicycle : Motion::SingleIntegrator;
  c.max_turn_rate = s.agents.max_turn_rate;
  c.dt = s.clock.dt;
  c.gradient.step = s.strategy.gradient.step;
  c.gradient.perturbation = s.strategy.gradient.perturbation;
  c.switching = switching_config(s.strategy.switching);
  c.fish = fish_config(s.strategy);
  if (c.strategy == Strategy::Surface) {
    // Every agent starts on its slot of the first (world-axes) Fig. 38 formation about the mean
    // of the scenario's start positions (agents.region gives the centre's start).
    c.surface.spec = s.strategy.surface;
    c.surface.noise = s.world.noise;
    for (const Vec3& p : scenario::start_positions(s, s.agents.count)) c.surface.centre += p;
    c.surface.centre /= s.agents.count;
    try {
      c.start = surface::SurfaceTeam(c.surface.spec, s.agents.count, c.surface.centre, c.surface.noise).formation()[id];
    } catch (const std::invalid_argument& e) {
      throw scenario::ScenarioError(s.source_path, 0, "agents.count", e.what());
    }
  }
  if (c.strategy == Strategy::Tracking) {
    c.tracking.team = tracking::team_params(s);
    for (const Vec3& p : scenario::start_positions(s, s.agents.count)) c.tracking.starts.emplace_back(p.head<2>());
  }
  c.seed = s.seed;
  return c;
}

}  // namespace swarm::agent
