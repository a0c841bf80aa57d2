#include "swarm/strategies/self_organize.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::strategies {

double slope_along_path(const VecX& readings, const MatX& path, int window) {
  const Eigen::Index np = readings.size();
  const Eigen::Index m = std::min<Eigen::Index>(np, std::max(window, 2));
  if (m < 2 || path.cols() != np) return 0.0;
  VecX s = VecX::Zero(m);
  for (Eigen::Index j = 1; j < m; ++j) s[j] = s[j - 1] + (path.col(np - m + j) - path.col(np - m + j - 1)).norm();
  const VecX y = readings.tail(m);
  const VecX ds = s.array() - s.mean();
  const double sxx = ds.squaredNorm();
  return sxx > 0 ? std::abs(ds.dot(y.array().matrix() - VecX::Constant(m, y.mean())) / sxx) : 0.0;
}

std::string describe(const GroupSizing& sizing) {
  return std::string("eq. (102) ") + core::to_string(sizing.variant) + ", sigma " + core::to_string(sizing.estimator) +
         ", |dz| " + core::to_string(sizing.delta_z);
}

GroupChoice choose_group(const VecX& readings, const MatX& path, const MatX& positions, int self,
                         const GroupSizing& sizing) {
  GroupChoice out;
  out.estimators = describe(sizing);
  out.slope = slope_along_path(readings, path, sizing.slope_window);
  core::NminInput in;
  in.p = sizing.p;
  in.epsilon = sizing.epsilon;
  in.m = sizing.m;
  in.variant = sizing.variant;
  in.radius = sizing.radius;
  in.dims = static_cast<int>(positions.rows());
  const int n = static_cast<int>(positions.cols());
  const auto res = core::nmin_from_path(readings, path, out.slope, in, sizing.estimator, {}, sizing.delta_z);
  int size = n;
  if (res) {
    out.feasible = true;
    out.n_min = res->nmin.n_min;
    out.noise_variance = res->noise.variance;
    out.delta_z = res->delta_z;
    out.bound = res->nmin.bound;
    size = std::min(out.n_min, n);
  } else {
    out.why = res.error().message;
  }
  out.members = core::nearest_group(positions, self, size);
  return out;
}

}  // namespace swarm::strategies
