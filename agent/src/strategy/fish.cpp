// strategy.type fish_two / fish_nonrigid / fish_rigid: gradient-free fish-school seeking
// (Sec. 5.3). Each agent uses its own reading and the poses of step k-1 of its neighbours on the
// line (agents id-1 and id+1).
#include <stdexcept>

#include "strategy/strategy.hpp"
#include "swarm/strategies/fish.hpp"

namespace swarm::agent::detail {
namespace {

class FishStrategy final : public AgentStrategy {
 public:
  explicit FishStrategy(AgentCore& core)
      : AgentStrategy(core), fish_(checked(core.cfg), static_cast<int>(core.cfg.id), core.cfg.agent_count) {
    core_.mode = msg::Mode::GradientFree;
  }

  void on_reading(const msg::Reading& r) override {
    core_.keep(Sample{r.step, r.position, r.value});
    core_.queue_measurement(r);
  }
  bool step(msg::Step, bool, Progress&, Vec3& move) override {
    move = Vec3::Zero();
    if (core_.history.empty()) return true;
    const AgentConfig& cfg = core_.cfg;
    strategies::FishNeighbours nb;
    if (cfg.id > 0)
      if (const msg::Pose* q = core_.peer_pose_at(cfg.id - 1, core_.step - 1)) nb.left = q->position;
    if (static_cast<int>(cfg.id) + 1 < cfg.agent_count)
      if (const msg::Pose* q = core_.peer_pose_at(cfg.id + 1, core_.step - 1)) nb.right = q->position;
    const Vec3 v = fish_.step(core_.history.back().value, core_.pose.position, nb);
    move = v * cfg.dt;
    return true;
  }

 private:
  static const strategies::FishParams& checked(const AgentConfig& cfg) {
    if (cfg.dims != 2) throw std::invalid_argument("fish-school seeking runs on 2D fields");
    return cfg.fish;
  }
  strategies::FishController fish_;
};

}  // namespace

std::unique_ptr<AgentStrategy> make_fish(AgentCore& core) { return std::make_unique<FishStrategy>(core); }

}  // namespace swarm::agent::detail
