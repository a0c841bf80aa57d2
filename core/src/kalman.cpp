#include "swarm/core/kalman.hpp"

#include "filter_detail.hpp"

namespace swarm::core {

template <int Dim>
void CooperativeKalman<Dim>::predict(const Cov& a, const State& h, const Cov& v) {
  // eq. (42): s(-) = A s(+) + h, P(-) = A P(+) A^T + V (symmetrised).
  s_ = a * s_ + h;
  Cov p = a * p_ * a.transpose() + v;
  p_ = 0.5 * (p + p.transpose());
}

template <int Dim>
Status CooperativeKalman<Dim>::update_weighted(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                                               const typename M::HessianVec& hvec, const MatX& ctwinv) {
  return detail::information_update(s_, p_, k_, Cov::Zero().eval(), y, c, d, hvec, ctwinv,
                                    "P(-)^-1 + C^T W^-1 C");
}

template <int Dim>
Status CooperativeKalman<Dim>::update(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                                      const typename M::HessianVec& hvec, const VecX& w_var) {
  if (auto st = detail::check_sizes(y.size(), c.rows(), d.rows(), w_var.size()); !st) return st;
  if ((w_var.array() <= 0.0).any()) return make_error(ErrorCode::NotPositiveDefinite, "W must be positive definite");
  return update_weighted(y, c, d, hvec, detail::weighted_obs_diag(c, w_var));
}

template <int Dim>
Status CooperativeKalman<Dim>::update_full(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                                           const typename M::HessianVec& hvec, const MatX& w) {
  if (auto st = detail::check_sizes(y.size(), c.rows(), d.rows(), w.rows()); !st) return st;
  if (w.cols() != w.rows()) return make_error(ErrorCode::InvalidArgument, "W must be square");
  auto ctwinv = detail::weighted_obs_full(c, w);
  if (!ctwinv) return ctwinv.error();
  return update_weighted(y, c, d, hvec, *ctwinv);
}

template class CooperativeKalman<2>;
template class CooperativeKalman<3>;

}  // namespace swarm::core
