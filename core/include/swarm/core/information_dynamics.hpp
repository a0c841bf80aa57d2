#pragma once
// Information dynamics of a cooperating group (thesis Sec. 4.1, eq. (7)-(10)), in 2D and 3D for
// any number of agents N. The state is s = [z(r_c), grad z(r_c)] at the formation centre r_c.
//   state equation (9):       s_k = A_{k-1} s_{k-1} + h_{k-1} + v_{k-1}
//   measurement equation (10): y_k = C_k s_k + D_k vec(H_{c,k}) + w_k
#include <Eigen/Core>

#include "swarm/core/types.hpp"

namespace swarm::core {

template <int Dim>
struct Model {
  static_assert(Dim == 2 || Dim == 3, "the thesis treats 2D and 3D fields");
  static constexpr int kState = Dim + 1;
  using Point = Eigen::Matrix<double, Dim, 1>;
  using Points = Eigen::Matrix<double, Dim, Eigen::Dynamic>;  // one column per agent
  using State = Eigen::Matrix<double, kState, 1>;
  using Cov = Eigen::Matrix<double, kState, kState>;
  using Hessian = Eigen::Matrix<double, Dim, Dim>;
  using HessianVec = Eigen::Matrix<double, Dim * Dim, 1>;
  using Obs = Eigen::Matrix<double, Eigen::Dynamic, kState>;         // C_k, N x (n+1)
  using HessObs = Eigen::Matrix<double, Eigen::Dynamic, Dim * Dim>;  // D_k, N x n^2
};
using Model2 = Model<2>;
using Model3 = Model<3>;

// r_c = (1/N) sum_i r_i (Sec. 4.1).
template <int Dim>
typename Model<Dim>::Point formation_center(const typename Model<Dim>::Points& r);

// A_{k-1} of eq. (9): [[1, dr^T], [0, I]] with dr = r_{c,k} - r_{c,k-1}.
template <int Dim>
typename Model<Dim>::Cov transition_matrix(const typename Model<Dim>::Point& dr);

// h_{k-1} of eq. (9): [0, H_{c,k-1} dr] (the Hessian term of the gradient's evolution, eq. (8)).
template <int Dim>
typename Model<Dim>::State hessian_input(const typename Model<Dim>::Hessian& h, const typename Model<Dim>::Point& dr);

// C_k of eq. (10): row i is [1, (r_i - r_c)^T].
template <int Dim>
typename Model<Dim>::Obs observation_matrix(const typename Model<Dim>::Points& r, const typename Model<Dim>::Point& rc);

// D_k of eq. (10): row i is (1/2) ((r_i - r_c) kron (r_i - r_c))^T.
template <int Dim>
typename Model<Dim>::HessObs hessian_matrix(const typename Model<Dim>::Points& r, const typename Model<Dim>::Point& rc);

// vec(H) in the thesis's order [H11 H12 H21 H22] (row-major), matching the Kronecker rows of D_k.
template <int Dim>
typename Model<Dim>::HessianVec hessian_vec(const typename Model<Dim>::Hessian& h);

// The noise-free readings predicted by eq. (10): C s + D vec(H).
template <int Dim>
VecX predicted_readings(const typename Model<Dim>::Obs& c, const typename Model<Dim>::HessObs& d,
                        const typename Model<Dim>::State& s, const typename Model<Dim>::HessianVec& hvec);

// Everything eq. (10) needs at one step for a group at positions r (centre computed here).
template <int Dim>
struct GroupGeometry {
  typename Model<Dim>::Point center;
  typename Model<Dim>::Obs c;
  typename Model<Dim>::HessObs d;
};
template <int Dim>
GroupGeometry<Dim> group_geometry(const typename Model<Dim>::Points& r);

}  // namespace swarm::core
