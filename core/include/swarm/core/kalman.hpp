#pragma once
// Cooperative Kalman filter of a group (thesis eq. (42)) on the model of eq. (9)-(10).
//
// Usage, once per group step k:
//   CooperativeKalman<2> f(s0, P0);
//   f.predict(transition_matrix<2>(dr), hessian_input<2>(H, dr), V);   // s(-), P(-)
//   auto st = f.update(y, g.c, g.d, hessian_vec<2>(H), w_var);         // s(+), P(+)
//   if (!st) { ...st.error()... }                                      // state left unchanged
//
// The update is computed in information form, P(+) = (P(-)^-1 + C^T W^-1 C)^-1 (the last line
// of eq. (42), which the print writes as "P_{k(+)}^- ="), with K = P(+) C^T W^-1, which equals
// the printed gain P(-) C^T [C P(-) C^T + W]^-1 (see cooperative_filter.hpp).
#include "swarm/core/cooperative_filter.hpp"

namespace swarm::core {

template <int Dim>
class CooperativeKalman : public CooperativeFilterBase<Dim> {
 public:
  using Base = CooperativeFilterBase<Dim>;
  using M = typename Base::M;
  using State = typename Base::State;
  using Cov = typename Base::Cov;

  CooperativeKalman(const State& s0, const Cov& p0) : Base(s0, p0) {}

  // eq. (42), last three lines, with W = diag(w_var) (one variance per agent).
  Status update(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                const typename M::HessianVec& hvec, const VecX& w_var) {
    return this->measure(y, c, d, hvec, w_var, Cov::Zero(), "P(-)^-1 + C^T W^-1 C");
  }
  // The same with a full measurement covariance W (N x N, SPD).
  Status update_full(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                     const typename M::HessianVec& hvec, const MatX& w) {
    return this->measure_full(y, c, d, hvec, w, Cov::Zero(), "P(-)^-1 + C^T W^-1 C");
  }
};

}  // namespace swarm::core
