#pragma once
// Cooperative H-infinity filter of a group (thesis eq. (12)-(15)) on the model of eq. (9)-(10).
//
// The printed recursion is a one-step predictor; it is split here into the same two calls as
// the Kalman filter (kalman.hpp), which compose to exactly eq. (14)-(15):
//   update():  S_k = P_k^-1 - Q/gamma^2 + C^T W^-1 C          (12)
//              K_k = S_k^-1 C^T W^-1                           (13)
//              s+  = s_k + K_k (y_k - C_k s_k - D_k vec H)     (14, inside A_k(...))
//              P+  = S_k^-1
//   predict(): s_{k+1} = A_k s+ + h_k                          (14)
//              P_{k+1} = A_k S_k^-1 A_k^T + V_k                (15)
// If S_k is not positive definite (the filter does not exist at this gamma, Thm 4.2.1 (19)),
// update() returns ErrorCode::NotPositiveDefinite and leaves the filter unchanged; it never
// produces NaN.
#include "swarm/core/expected.hpp"
#include "swarm/core/information_dynamics.hpp"

namespace swarm::core {

template <int Dim>
class CooperativeHinf {
 public:
  using M = Model<Dim>;
  using State = typename M::State;
  using Cov = typename M::Cov;

  // gamma: the attenuation level of J < gamma^2 (eq. (11)); q: the error weight Q_k.
  CooperativeHinf(const State& s0, const Cov& p0, double gamma, const Cov& q)
      : s_(s0), p_(p0), gamma_(gamma), q_(q) {}

  void predict(const Cov& a, const State& h, const Cov& v);
  Status update(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                const typename M::HessianVec& hvec, const VecX& w_var);
  Status update_full(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                     const typename M::HessianVec& hvec, const MatX& w);

  const State& state() const { return s_; }
  const Cov& covariance() const { return p_; }  // P_k after predict, S_k^-1 after update
  const MatX& gain() const { return k_; }
  double gamma() const { return gamma_; }
  void set_gamma(double g) { gamma_ = g; }
  void reset(const State& s0, const Cov& p0) { s_ = s0; p_ = p0; }
  const Cov& q() const { return q_; }

 private:
  Status update_weighted(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                         const typename M::HessianVec& hvec, const MatX& ctwinv);
  State s_;
  Cov p_;
  double gamma_;
  Cov q_;
  MatX k_;
};

}  // namespace swarm::core
