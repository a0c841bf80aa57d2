// strategy.type gradient: individual gradient seeking (eq. (49)-(52)), in 2D and 3D. It waits
// for no one (uses_peers() is false) and publishes its readings as measurements for the record.
#include "strategy/gradient.hpp"

namespace swarm::agent::detail {
namespace {

class GradientStrategy final : public AgentStrategy {
 public:
  explicit GradientStrategy(AgentCore& core) : AgentStrategy(core), seeker_(gradient_seeker(core.cfg)) {}

  bool uses_peers() const override { return false; }
  void on_reading(const msg::Reading& r) override {
    core_.keep(Sample{r.step, r.position, r.value});
    core_.queue_measurement(r);
  }
  bool step(msg::Step, bool, Progress&, Vec3& move) override {
    move = seeker_.move(core_.history);
    return true;
  }
  std::optional<Vec3> last_gradient() const override { return seeker_.last_gradient(); }

 private:
  strategies::GradientSeeker seeker_;
};

}  // namespace

strategies::GradientSeeker gradient_seeker(const AgentConfig& cfg) {
  constexpr std::uint64_t kPerturbationStream = 0xA6E47;
  return strategies::GradientSeeker(cfg.gradient, cfg.dims,
                                    Rng(derive_seed(cfg.seed, {cfg.id, cfg.incarnation, kPerturbationStream})));
}

std::unique_ptr<AgentStrategy> make_gradient(AgentCore& core) { return std::make_unique<GradientStrategy>(core); }

}  // namespace swarm::agent::detail
