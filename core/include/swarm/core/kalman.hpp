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
// the printed gain P(-) C^T [C P(-) C^T + W]^-1. Every inverse is a Cholesky/LDLT solve, the
// result is symmetrised and, being the inverse of PD + PSD, stays symmetric positive definite
// like the Joseph form; the cost is O(N) in the number of agents instead of an N x N solve.
#include "swarm/core/expected.hpp"
#include "swarm/core/information_dynamics.hpp"

namespace swarm::core {

template <int Dim>
class CooperativeKalman {
 public:
  using M = Model<Dim>;
  using State = typename M::State;
  using Cov = typename M::Cov;

  CooperativeKalman(const State& s0, const Cov& p0) : s_(s0), p_(p0) {}

  // eq. (42), first two lines: s(-) = A s(+) + h, P(-) = A P(+) A^T + V.
  void predict(const Cov& a, const State& h, const Cov& v);

  // eq. (42), last three lines, with W = diag(w_var) (one variance per agent).
  Status update(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                const typename M::HessianVec& hvec, const VecX& w_var);
  // The same with a full measurement covariance W (N x N, SPD).
  Status update_full(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                     const typename M::HessianVec& hvec, const MatX& w);

  const State& state() const { return s_; }
  const Cov& covariance() const { return p_; }
  const MatX& gain() const { return k_; }  // K_k of the last update, (n+1) x N
  void reset(const State& s0, const Cov& p0) { s_ = s0; p_ = p0; }

 private:
  Status update_weighted(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                         const typename M::HessianVec& hvec, const MatX& ctwinv);
  State s_;
  Cov p_;
  MatX k_;
};

}  // namespace swarm::core
