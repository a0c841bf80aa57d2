#pragma once
// Private helpers shared by the cooperative Kalman and H-infinity filters.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <string>

#include "swarm/core/expected.hpp"
#include "swarm/core/types.hpp"

namespace swarm::core::detail {

// C^T W^-1 for a diagonal W = diag(w_var): (n+1) x N.
template <typename Obs>
MatX weighted_obs_diag(const Obs& c, const VecX& w_var) {
  return c.transpose() * w_var.cwiseInverse().asDiagonal();
}

// C^T W^-1 for a full SPD W, by an LDLT solve (never an explicit inverse).
template <typename Obs>
Expected<MatX> weighted_obs_full(const Obs& c, const MatX& w) {
  Eigen::LDLT<MatX> ldlt(w);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || (ldlt.vectorD().array() <= 0.0).any())
    return make_error(ErrorCode::NotPositiveDefinite, "measurement weight W is not positive definite");
  return MatX(ldlt.solve(MatX(c)).transpose());
}

// Inverse of a small SPD matrix through Cholesky; error if not PD. The result is symmetrised.
template <typename Mat>
Expected<Mat> spd_inverse(const Mat& m, const char* what) {
  Eigen::LLT<Mat> llt(m);
  if (llt.info() != Eigen::Success || !m.allFinite())
    return make_error(ErrorCode::NotPositiveDefinite, std::string(what) + " is not positive definite");
  // Column by column: for these small fixed sizes the vector solves are inlined, where a solve
  // with a matrix right-hand side goes through Eigen's general blocked kernel (5x slower).
  Mat inv(m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    typename Mat::ColXpr col = inv.col(j);
    col.setZero();
    col[j] = 1.0;
    llt.solveInPlace(col);
  }
  inv = 0.5 * (inv + inv.transpose()).eval();
  if (!inv.allFinite())
    return make_error(ErrorCode::NotPositiveDefinite, std::string(what) + " is numerically singular");
  return inv;
}

inline Status check_sizes(Eigen::Index y, Eigen::Index c_rows, Eigen::Index d_rows, Eigen::Index w) {
  if (y != c_rows || d_rows != c_rows || w != c_rows)
    return make_error(ErrorCode::InvalidArgument, "y, C, D and W must all have one row per agent");
  if (y == 0) return make_error(ErrorCode::InvalidArgument, "no readings");
  return ok_status();
}

// The measurement step both filters share, in information form:
//   L = P^-1 + extra + C^T W^-1 C;  K = L^-1 C^T W^-1;  s += K (y - C s - D h);  P = L^-1.
// Kalman: extra = 0 (eq. (42)); H-infinity: extra = -Q / gamma^2 (eq. (12)-(14)).
// On failure (P or L not positive definite) nothing is modified.
template <typename State, typename Cov, typename Obs, typename HessObs, typename HVec>
Status information_update(State& s, Cov& p, MatX& k, const Cov& extra, const VecX& y, const Obs& c, const HessObs& d,
                          const HVec& hvec, const MatX& ctwinv, const char* what) {
  auto pinv = spd_inverse<Cov>(p, "the prior covariance P_k");
  if (!pinv) return pinv.error();
  const Cov info = *pinv + extra + ctwinv * c;
  auto post = spd_inverse<Cov>(info, what);
  if (!post) return post.error();
  MatX gain = (*post) * ctwinv;
  const VecX innovation = y - c * s - d * hvec;
  const State s_new = s + gain * innovation;
  if (!s_new.allFinite()) return make_error(ErrorCode::InvalidArgument, "non-finite readings or model");
  s = s_new;
  p = *post;
  k = std::move(gain);
  return ok_status();
}

}  // namespace swarm::core::detail
