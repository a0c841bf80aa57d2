#include "swarm/core/hinf.hpp"

#include "filter_detail.hpp"

namespace swarm::core {

template <int Dim>
void CooperativeHinf<Dim>::predict(const Cov& a, const State& h, const Cov& v) {
  // eq. (14)-(15): s_{k+1} = A s+ + h, P_{k+1} = A S^-1 A^T + V (P holds S^-1 after update()).
  s_ = a * s_ + h;
  Cov p = a * p_ * a.transpose() + v;
  p_ = 0.5 * (p + p.transpose());
}

template <int Dim>
Status CooperativeHinf<Dim>::update_weighted(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                                             const typename M::HessianVec& hvec, const MatX& ctwinv) {
  if (!(gamma_ > 0.0)) return make_error(ErrorCode::InvalidArgument, "gamma must be > 0");
  const Cov extra = -q_ / (gamma_ * gamma_);  // eq. (12): -Q_k / gamma^2
  return detail::information_update(s_, p_, k_, extra, y, c, d, hvec, ctwinv,
                                    "S_k = P_k^-1 - Q/gamma^2 + C^T W^-1 C (eq. (12))");
}

template <int Dim>
Status CooperativeHinf<Dim>::update(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                                    const typename M::HessianVec& hvec, const VecX& w_var) {
  if (auto st = detail::check_sizes(y.size(), c.rows(), d.rows(), w_var.size()); !st) return st;
  if ((w_var.array() <= 0.0).any()) return make_error(ErrorCode::NotPositiveDefinite, "W must be positive definite");
  return update_weighted(y, c, d, hvec, detail::weighted_obs_diag(c, w_var));
}

template <int Dim>
Status CooperativeHinf<Dim>::update_full(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                                         const typename M::HessianVec& hvec, const MatX& w) {
  if (auto st = detail::check_sizes(y.size(), c.rows(), d.rows(), w.rows()); !st) return st;
  if (w.cols() != w.rows()) return make_error(ErrorCode::InvalidArgument, "W must be square");
  auto ctwinv = detail::weighted_obs_full(c, w);
  if (!ctwinv) return ctwinv.error();
  return update_weighted(y, c, d, hvec, *ctwinv);
}

template class CooperativeHinf<2>;
template class CooperativeHinf<3>;

}  // namespace swarm::core
