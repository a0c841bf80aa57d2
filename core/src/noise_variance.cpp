#include "swarm/core/noise_variance.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace swarm::core {

const char* to_string(NoiseEstimator e) {
  switch (e) {
    case NoiseEstimator::SampleVariance: return "sample_variance_eq46";
    case NoiseEstimator::Detrended: return "detrended";
  }
  return "unknown";
}

Expected<NoiseVarianceEstimate> sample_variance_eq46(const VecX& y) {
  if (y.size() < 2) return make_error(ErrorCode::InvalidArgument, "eq. (46) needs at least 2 readings");
  const double mean = y.mean();
  NoiseVarianceEstimate e;
  e.variance = (y.array() - mean).square().sum() / static_cast<double>(y.size());  // 1/M, as printed
  e.dof = static_cast<int>(y.size()) - 1;
  e.estimator = NoiseEstimator::SampleVariance;
  e.method = "eq. (46) sample variance of the agent's own readings (1/M)";
  return e;
}

Expected<NoiseVarianceEstimate> detrended_variance(const VecX& y, const VecX& s, const DetrendOptions& opt) {
  if (y.size() != s.size())
    return make_error(ErrorCode::InvalidArgument, "readings and path parameter differ in length");
  if (opt.degree < 0 || opt.degree > 4) return make_error(ErrorCode::InvalidArgument, "degree must be in 0..4");
  const int m = static_cast<int>(y.size());
  const int need = opt.degree + 2;
  const int window = opt.window <= 0 ? m : opt.window;
  if (window < need || m < need)
    return make_error(ErrorCode::InvalidArgument, "detrended estimate needs at least degree + 2 readings per window");
  double rss = 0.0;
  int dof = 0;
  for (int start = 0; start + need <= m; start += window) {
    const int len = std::min(window, m - start);
    if (len < need) break;  // a short tail is left out
    const VecX seg_s = s.segment(start, len);
    // Centre and scale the parameter for a well-conditioned Vandermonde matrix.
    const double mid = 0.5 * (seg_s.maxCoeff() + seg_s.minCoeff());
    double half = 0.5 * (seg_s.maxCoeff() - seg_s.minCoeff());
    if (!(half > 0.0)) half = 1.0;
    MatX v(len, opt.degree + 1);
    for (int i = 0; i < len; ++i) {
      const double t = (seg_s(i) - mid) / half;
      double pw = 1.0;
      for (int d = 0; d <= opt.degree; ++d, pw *= t) v(i, d) = pw;
    }
    Eigen::ColPivHouseholderQR<MatX> qr(v);
    const VecX seg_y = y.segment(start, len);
    const VecX coef = qr.solve(seg_y);
    rss += (seg_y - v * coef).squaredNorm();
    dof += len - static_cast<int>(qr.rank());  // a stationary agent (rank 1) keeps len - 1
  }
  if (dof <= 0) return make_error(ErrorCode::InvalidArgument, "no degrees of freedom left after the fit");
  NoiseVarianceEstimate e;
  e.variance = rss / dof;
  e.dof = dof;
  e.estimator = NoiseEstimator::Detrended;
  e.method = std::string("residual variance of a local ") +
             (opt.degree == 1   ? "linear"
              : opt.degree == 2 ? "quadratic"
                                : "polynomial") +
             " fit of the readings along the path (RSS/dof)";
  return e;
}

VecX arc_length(const MatX& path) {
  VecX s = VecX::Zero(path.cols());
  for (Eigen::Index i = 1; i < path.cols(); ++i) s(i) = s(i - 1) + (path.col(i) - path.col(i - 1)).norm();
  return s;
}

Expected<NoiseVarianceEstimate> estimate_noise_variance(const VecX& readings, const MatX& path, NoiseEstimator e,
                                                        const DetrendOptions& opt) {
  if (e == NoiseEstimator::SampleVariance) return sample_variance_eq46(readings);
  if (path.cols() != readings.size()) return make_error(ErrorCode::InvalidArgument, "one path point per reading");
  VecX s = arc_length(path);
  // An agent that has not moved: fall back to the reading index as the path parameter.
  if (s.size() > 0 && !(s(s.size() - 1) > 0.0))
    s = VecX::LinSpaced(readings.size(), 0.0, static_cast<double>(readings.size() - 1));
  return detrended_variance(readings, s, opt);
}

}  // namespace swarm::core
