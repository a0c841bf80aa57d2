// strategy.type switching: individual gradient seeking until the Razumikhin condition fires
// (Alg. 6.1.4), then a request for help with Alg. 6.3.1's N_min, the cooperative step, and the
// SNR back-switch (Alg. 6.2.1) to individual again (group_seeking.hpp).
#include "strategy/group_seeking.hpp"

namespace swarm::agent::detail {
namespace {

class SwitchingStrategy final : public GroupSeeking {
 public:
  using GroupSeeking::GroupSeeking;

 protected:
  bool requests_on_razumikhin() const override { return true; }
  bool asks_again_when_refused() const override { return false; }
  bool everyone_joins() const override { return core_.cfg.switching.nmin_all; }
};

}  // namespace

std::unique_ptr<AgentStrategy> make_switching(AgentCore& core) { return std::make_unique<SwitchingStrategy>(core); }

}  // namespace swarm::agent::detail
