// strategy.type surface_curve: level-surface curve tracking in 3D (Ch. VII). The team protocol of
// tracking with each agent's field reading: every agent publishes its reading of step k-1,
// waits for every live agent's, steps the whole surface::SurfaceTeam itself and takes its slot
// of the next Fig. 38 formation exactly (the ideal formation control of Sec. 7.2.2).
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "strategy/strategy.hpp"
#include "swarm/surface/team.hpp"

namespace swarm::agent::detail {
namespace {

const AgentConfig& checked(const AgentConfig& cfg) {
  if (cfg.dims != 3) throw std::invalid_argument("level-surface curve tracking runs on a 3D field");
  return cfg;
}

class SurfaceStrategy final : public AgentStrategy {
 public:
  explicit SurfaceStrategy(AgentCore& core)
      : AgentStrategy(core),
        surface_(checked(core.cfg).surface.spec, core.cfg.agent_count, core.cfg.surface.centre,
                 core.cfg.surface.noise) {  // checks the layout
    core_.mode = msg::Mode::LevelSurface;
  }

  void on_reading(const msg::Reading& r) override { core_.keep(Sample{r.step, r.position, r.value}); }
  bool step(msg::Step k, bool force, Progress& pr, Vec3& move) override;

 private:
  surface::SurfaceTeam surface_;
  std::vector<const msg::Measurement*> team_have_;  // per agent, its measurement of k-1
};

bool SurfaceStrategy::step(msg::Step k, bool force, Progress& pr, Vec3& move) {
  const AgentConfig& cfg = core_.cfg;
  const int self = static_cast<int>(cfg.id);
  if (core_.phase == Phase::Gated) {  // A: our reading of step k-1 (taken at our slot of the formation)
    core_.share_own_reading(k, 1, nullptr, pr);
    core_.phase = Phase::Measured;
  }
  if (core_.phase == Phase::Measured) {  // B: every agent's reading of k-1; the team's step
    if (!core_.team_measurements(k, force, pr, team_have_)) return false;
    std::string lacking;
    for (std::size_t a = 0; a < team_have_.size(); ++a)
      if (!team_have_[a]) lacking += (lacking.empty() ? "" : ", ") + std::to_string(a);
    if (!lacking.empty()) {
      // Prop. 7.2.4 needs all N readings of a step: without one the formation holds this step.
      core_.event(pr, "surface_step_skipped",
                  nlohmann::json{{"agent", cfg.id}, {"step", k - 1}, {"missing", lacking}}.dump());
    } else {
      VecX y(cfg.agent_count);
      for (std::size_t a = 0; a < team_have_.size(); ++a) y[static_cast<Eigen::Index>(a)] = team_have_[a]->value;
      surface_.step(y);
      std::vector<int> all(static_cast<std::size_t>(cfg.agent_count));
      for (std::size_t a = 0; a < all.size(); ++a) all[a] = static_cast<int>(a);
      if (core_.lowest_live(all) == self) {  // the record of the run: what the team estimated
        const surface::SurfaceRecord& r = surface_.last();
        msg::GroupEstimate e;
        e.group_id = 1;
        e.step = k - 1;
        e.estimator_id = cfg.id;
        e.center = r.centre;
        e.value = r.estimated_value;
        e.gradient = r.gradient;
        e.state = {r.estimated_value, r.gradient.x(), r.gradient.y(), r.gradient.z(), r.x1.x(),
                   r.x1.y(),          r.x1.z(),       r.kappa1,       r.kappa2,       r.kappa_g};
        e.covariance.assign(r.covariance.data(), r.covariance.data() + 16);
        e.hessian.assign(r.hessian.data(), r.hessian.data() + 9);
        e.filter = "surface";
        for (std::size_t a = 0; a < surface_.formation().size(); ++a)
          e.targets.push_back(msg::FormationTarget{static_cast<msg::AgentId>(a), surface_.formation()[a]});
        pr.out.estimates.push_back(std::move(e));
      }
    }
    core_.phase = Phase::Estimated;
  }
  // C: to our slot of the next formation, exactly.
  move = Vec3::Zero();
  core_.place_at = surface_.formation()[static_cast<std::size_t>(self)];
  return true;
}

}  // namespace

std::unique_ptr<AgentStrategy> make_surface(AgentCore& core) { return std::make_unique<SurfaceStrategy>(core); }

}  // namespace swarm::agent::detail
