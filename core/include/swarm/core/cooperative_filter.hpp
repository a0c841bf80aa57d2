#pragma once
// What the cooperative Kalman (kalman.hpp) and H-infinity (hinf.hpp) filters share: the state
// [z, grad z] at the formation centre with its covariance, the time update of eq. (9), and the
// information-form measurement step of eq. (10)
//   L = P^-1 + extra + C^T W^-1 C;  K = L^-1 C^T W^-1;  s += K (y - C s - D vec H);  P = L^-1
// (Kalman: extra = 0; H-infinity: extra = -Q / gamma^2). Every inverse is a Cholesky/LDLT solve;
// the result is symmetrised and, being the inverse of a PD matrix, stays SPD (as the Joseph form
// would); the cost is linear in the number of agents N.
#include "swarm/core/expected.hpp"
#include "swarm/core/information_dynamics.hpp"

namespace swarm::core {

template <int Dim>
class CooperativeFilterBase {
 public:
  using M = Model<Dim>;
  using State = typename M::State;
  using Cov = typename M::Cov;

  // Time update, eq. (9) / eq. (42) first lines / eq. (14)-(15): s = A s + h, P = A P A^T + V.
  void predict(const Cov& a, const State& h, const Cov& v);

  const State& state() const { return s_; }
  const Cov& covariance() const { return p_; }
  const MatX& gain() const { return k_; }  // K_k of the last update, (n+1) x N
  void reset(const State& s0, const Cov& p0) {
    s_ = s0;
    p_ = p0;
  }

 protected:
  CooperativeFilterBase(const State& s0, const Cov& p0) : s_(s0), p_(p0) {}
  // Measurement step with W = diag(w_var), or a full SPD W. On error nothing changes.
  Status measure(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                 const typename M::HessianVec& hvec, const VecX& w_var, const Cov& extra, const char* what);
  Status measure_full(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                      const typename M::HessianVec& hvec, const MatX& w, const Cov& extra, const char* what);

 private:
  Status measure_weighted(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                          const typename M::HessianVec& hvec, const MatX& ctwinv, const Cov& extra, const char* what);
  State s_;
  Cov p_;
  MatX k_;
};

}  // namespace swarm::core
