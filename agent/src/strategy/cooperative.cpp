// strategy.type cooperative: one group of every agent from the first step (Sec. 6.3's
// cooperative runs). Agent 0 asks everyone at step 0 (its first pose says Requesting); a refused
// request (e.g. candidates not yet reachable at start-up) is asked again from the next pose. The
// group step and the SNR back-switch are the switching strategy's (group_seeking.hpp).
#include "strategy/group_seeking.hpp"

namespace swarm::agent::detail {
namespace {

class CooperativeStrategy final : public GroupSeeking {
 public:
  explicit CooperativeStrategy(AgentCore& core) : GroupSeeking(core) {
    if (core.cfg.id == 0 && core.cfg.incarnation == 0) request_at(0);
  }

 protected:
  bool requests_on_razumikhin() const override { return false; }
  bool asks_again_when_refused() const override { return true; }
  bool everyone_joins() const override { return true; }
};

}  // namespace

std::unique_ptr<AgentStrategy> make_cooperative(AgentCore& core) { return std::make_unique<CooperativeStrategy>(core); }

}  // namespace swarm::agent::detail
