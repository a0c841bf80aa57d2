// Uses swarm's installed mathematics the way a user's project would: N_min for Sec. 6.3.3's
// noise (eq. (101)-(102)), one cooperative Kalman step (eq. (42)) and a message type.
#include <cstdio>

#include "swarm/core/formation.hpp"
#include "swarm/core/information_dynamics.hpp"
#include "swarm/core/kalman.hpp"
#include "swarm/core/nmin.hpp"
#include "swarm/messages.hpp"

int main() {
  using namespace swarm::core;
  NminInput in;
  in.sigma = 1.0;
  in.delta_z = 0.5;
  in.p = 0.9;
  const auto n = compute_nmin(in);
  if (!n) {
    std::fprintf(stderr, "compute_nmin: %s\n", n.error().message.c_str());
    return 1;
  }
  const auto geo = group_geometry<2>(regular_polygon(4, 0.5));
  CooperativeKalman<2> f(Model<2>::State::Zero(), Model<2>::Cov::Identity());
  const auto st =
      f.update(swarm::VecX::Ones(4), geo.c, geo.d, Model<2>::HessianVec::Zero(), swarm::VecX::Constant(4, 0.1));
  if (!st) {
    std::fprintf(stderr, "update: %s\n", st.error().message.c_str());
    return 1;
  }
  swarm::msg::Pose pose;
  pose.agent_id = 7;
  std::printf("n_min %d z %.6f agent %u\n", n->n_min, f.state()(0), static_cast<unsigned>(pose.agent_id));
  return 0;
}
