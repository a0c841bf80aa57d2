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
// produces NaN. covariance() is P_k after predict() and S_k^-1 after update().
#include "swarm/core/cooperative_filter.hpp"

namespace swarm::core {

template <int Dim>
class CooperativeHinf : public CooperativeFilterBase<Dim> {
 public:
  using Base = CooperativeFilterBase<Dim>;
  using M = typename Base::M;
  using State = typename Base::State;
  using Cov = typename Base::Cov;

  // gamma: the attenuation level of J < gamma^2 (eq. (11)); q: the error weight Q_k.
  CooperativeHinf(const State& s0, const Cov& p0, double gamma, const Cov& q) : Base(s0, p0), gamma_(gamma), q_(q) {}

  Status update(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                const typename M::HessianVec& hvec, const VecX& w_var) {
    if (!(gamma_ > 0.0)) return make_error(ErrorCode::InvalidArgument, "gamma must be > 0");
    return this->measure(y, c, d, hvec, w_var, extra(), kWhat);
  }
  Status update_full(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                     const typename M::HessianVec& hvec, const MatX& w) {
    if (!(gamma_ > 0.0)) return make_error(ErrorCode::InvalidArgument, "gamma must be > 0");
    return this->measure_full(y, c, d, hvec, w, extra(), kWhat);
  }

  double gamma() const { return gamma_; }
  void set_gamma(double g) { gamma_ = g; }
  const Cov& q() const { return q_; }

 private:
  static constexpr const char* kWhat = "S_k = P_k^-1 - Q/gamma^2 + C^T W^-1 C (eq. (12))";
  Cov extra() const { return -q_ / (gamma_ * gamma_); }  // eq. (12): -Q_k / gamma^2
  double gamma_;
  Cov q_;
};

}  // namespace swarm::core
