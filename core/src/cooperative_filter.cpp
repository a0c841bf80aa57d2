#include "swarm/core/cooperative_filter.hpp"

#include "filter_detail.hpp"

namespace swarm::core {

template <int Dim>
void CooperativeFilterBase<Dim>::predict(const Cov& a, const State& h, const Cov& v) {
  s_ = a * s_ + h;
  const Cov p = a * p_ * a.transpose() + v;
  p_ = 0.5 * (p + p.transpose());
}

template <int Dim>
Status CooperativeFilterBase<Dim>::measure_weighted(const VecX& y, const typename M::Obs& c,
                                                    const typename M::HessObs& d, const typename M::HessianVec& hvec,
                                                    const MatX& ctwinv, const Cov& extra, const char* what) {
  return detail::information_update(s_, p_, k_, extra, y, c, d, hvec, ctwinv, what);
}

template <int Dim>
Status CooperativeFilterBase<Dim>::measure(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                                           const typename M::HessianVec& hvec, const VecX& w_var, const Cov& extra,
                                           const char* what) {
  if (auto st = detail::check_sizes(y.size(), c.rows(), d.rows(), w_var.size()); !st) return st;
  if (!((w_var.array() > 0.0).all())) return make_error(ErrorCode::NotPositiveDefinite, "W must be positive definite");
  return measure_weighted(y, c, d, hvec, detail::weighted_obs_diag(c, w_var), extra, what);
}

template <int Dim>
Status CooperativeFilterBase<Dim>::measure_full(const VecX& y, const typename M::Obs& c, const typename M::HessObs& d,
                                                const typename M::HessianVec& hvec, const MatX& w, const Cov& extra,
                                                const char* what) {
  if (auto st = detail::check_sizes(y.size(), c.rows(), d.rows(), w.rows()); !st) return st;
  if (w.cols() != w.rows()) return make_error(ErrorCode::InvalidArgument, "W must be square");
  auto ctwinv = detail::weighted_obs_full(c, w);
  if (!ctwinv) return ctwinv.error();
  return measure_weighted(y, c, d, hvec, *ctwinv, extra, what);
}

template class CooperativeFilterBase<2>;
template class CooperativeFilterBase<3>;

}  // namespace swarm::core
