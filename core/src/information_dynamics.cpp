#include "swarm/core/information_dynamics.hpp"

namespace swarm::core {

template <int Dim>
typename Model<Dim>::Point formation_center(const typename Model<Dim>::Points& r) {
  if (r.cols() == 0) return Model<Dim>::Point::Zero();
  return r.rowwise().mean();
}

template <int Dim>
typename Model<Dim>::Cov transition_matrix(const typename Model<Dim>::Point& dr) {
  typename Model<Dim>::Cov a = Model<Dim>::Cov::Identity();
  a.template block<1, Dim>(0, 1) = dr.transpose();
  return a;
}

template <int Dim>
typename Model<Dim>::State hessian_input(const typename Model<Dim>::Hessian& h, const typename Model<Dim>::Point& dr) {
  typename Model<Dim>::State out;
  out(0) = 0.0;
  out.template tail<Dim>() = h * dr;
  return out;
}

template <int Dim>
typename Model<Dim>::Obs observation_matrix(const typename Model<Dim>::Points& r,
                                            const typename Model<Dim>::Point& rc) {
  typename Model<Dim>::Obs c(r.cols(), Model<Dim>::kState);
  c.col(0).setOnes();
  c.template rightCols<Dim>() = (r.colwise() - rc).transpose();
  return c;
}

template <int Dim>
typename Model<Dim>::HessObs hessian_matrix(const typename Model<Dim>::Points& r,
                                            const typename Model<Dim>::Point& rc) {
  typename Model<Dim>::HessObs d(r.cols(), Dim * Dim);
  for (Eigen::Index i = 0; i < r.cols(); ++i) {
    const typename Model<Dim>::Point di = r.col(i) - rc;
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) d(i, a * Dim + b) = 0.5 * di(a) * di(b);
  }
  return d;
}

template <int Dim>
typename Model<Dim>::HessianVec hessian_vec(const typename Model<Dim>::Hessian& h) {
  typename Model<Dim>::HessianVec v;
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b) v(a * Dim + b) = h(a, b);
  return v;
}

template <int Dim>
VecX predicted_readings(const typename Model<Dim>::Obs& c, const typename Model<Dim>::HessObs& d,
                        const typename Model<Dim>::State& s, const typename Model<Dim>::HessianVec& hvec) {
  return c * s + d * hvec;
}

template <int Dim>
GroupGeometry<Dim> group_geometry(const typename Model<Dim>::Points& r) {
  GroupGeometry<Dim> g;
  g.center = formation_center<Dim>(r);
  g.c = observation_matrix<Dim>(r, g.center);
  g.d = hessian_matrix<Dim>(r, g.center);
  return g;
}

#define SWARM_INSTANTIATE(D)                                                                                  \
  template Model<D>::Point formation_center<D>(const Model<D>::Points&);                                      \
  template Model<D>::Cov transition_matrix<D>(const Model<D>::Point&);                                        \
  template Model<D>::State hessian_input<D>(const Model<D>::Hessian&, const Model<D>::Point&);                \
  template Model<D>::Obs observation_matrix<D>(const Model<D>::Points&, const Model<D>::Point&);              \
  template Model<D>::HessObs hessian_matrix<D>(const Model<D>::Points&, const Model<D>::Point&);              \
  template Model<D>::HessianVec hessian_vec<D>(const Model<D>::Hessian&);                                     \
  template VecX predicted_readings<D>(const Model<D>::Obs&, const Model<D>::HessObs&, const Model<D>::State&, \
                                      const Model<D>::HessianVec&);                                           \
  template GroupGeometry<D> group_geometry<D>(const Model<D>::Points&);
SWARM_INSTANTIATE(2)
SWARM_INSTANTIATE(3)
#undef SWARM_INSTANTIATE

}  // namespace swarm::core
