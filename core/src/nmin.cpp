#include "swarm/core/nmin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "swarm/core/erf.hpp"
#include "swarm/core/feasibility.hpp"
#include "swarm/core/formation.hpp"

namespace swarm::core {
namespace {

Error bad(const std::string& what) { return make_error(ErrorCode::InvalidArgument, what); }

// The smallest integer strictly above `bound` (at least 1).
int smallest_integer_above(double bound) {
  if (!(bound >= 1.0)) return 1;
  if (bound > 1e9) return std::numeric_limits<int>::max();
  return static_cast<int>(std::floor(bound)) + 1;
}

// Default formation for the numerical check: a regular polygon (2D) or, in 3D, the Ch. VII
// layout when it applies, else a centred sphere lattice.
MatX default_formation(int n, int dims, double radius, bool curvature) {
  if (dims == 2) return regular_polygon(n, radius);
  if (curvature && n >= 5) return *taubin_formation(n, radius, radius);
  return sphere_formation(n, radius);
}

}  // namespace

const char* to_string(NminVariant v) { return v == NminVariant::Thesis ? "thesis" : "exact"; }

double delta_z_estimate(double step, double grad_norm_estimate) { return std::fabs(step * grad_norm_estimate); }

const char* to_string(DeltaZEstimate d) {
  switch (d) {
    case DeltaZEstimate::StepTimesGradient: return "step_gradient";
    case DeltaZEstimate::ReadingDifference: return "reading_difference";
    case DeltaZEstimate::DifferenceRms: return "difference_rms";
  }
  return "unknown";
}

double difference_rms(const VecX& readings, int window) {
  const Eigen::Index n = readings.size();
  const Eigen::Index m = window <= 0 ? n : std::min<Eigen::Index>(n, window);
  if (m < 2) return 0.0;
  const VecX y = readings.tail(m);
  return std::sqrt((y.tail(m - 1) - y.head(m - 1)).squaredNorm() / static_cast<double>(m - 1));
}

double posterior_field_variance(int n_agents, double sigma_v, double sigma_w) {
  const double s2 = sigma_v * sigma_v, s3 = sigma_w * sigma_w;
  return -0.5 * s2 + 0.5 * sigma_v * std::sqrt(s2 + 4.0 * s3 / n_agents);
}

int observable_minimum(int dims, bool require_curvature) {
  if (dims == 3) return require_curvature ? 6 : 4;
  return 3;
}

Expected<NminResult> compute_nmin(const NminInput& in) {
  if (!(in.p > 0.0 && in.p < 1.0)) return bad("p must be in (0, 1)");
  if (!(in.sigma >= 0.0) || !std::isfinite(in.sigma)) return bad("sigma must be >= 0");
  if (!(in.epsilon >= 0.0)) return bad("epsilon must be >= 0");
  if (!(in.m > 0.0)) return bad("m must be > 0");
  if (!(in.delta_z >= 0.0)) return bad("delta_z must be >= 0 (it is |z(r_k+1) - z(r_k)|)");
  if (in.dims != 2 && in.dims != 3) return bad("dims must be 2 or 3");
  if (!(in.radius > 0.0)) return bad("radius must be > 0");

  NminResult r;
  r.variant = in.variant;
  r.observable_min = observable_minimum(in.dims, in.require_curvature && in.dims == 3);
  const double margin = in.delta_z - in.epsilon;
  const double ep = erfinv(in.p);

  if (in.variant == NminVariant::Thesis) {
    // eq. (47) as printed.
    r.equation = "eq. (47) as printed (built on the misprinted eq. (43))";
    const double s4 = std::pow(in.sigma, 4);
    const double x4 = std::pow(margin / ep, 4);
    const double denom = in.m * in.m * x4 - 4.0 * s4;
    if (margin <= 0.0)
      r.warning = "delta_z <= epsilon: eq. (47)'s 4th power hides the sign; no group makes this step coherent";
    if (!(denom > 0.0))
      return make_error(ErrorCode::Infeasible, "eq. (47): m^2 ((dz - eps)/erf^-1(p))^4 <= 4 sigma^4 (dz " +
                                                   std::to_string(in.delta_z) + ", sigma " + std::to_string(in.sigma) +
                                                   "), no group size suffices");
    r.bound = 16.0 * s4 / denom;
  } else {
    r.equation = "exact: correct steady-state Kalman posterior variance (eq. (43) corrected) in eq. (5)";
    if (margin <= 0.0)
      return make_error(ErrorCode::Infeasible, "delta_z <= epsilon: no group size makes this seeking step coherent");
    const double t = std::pow(margin / (2.0 * ep), 2);  // eq. (5): admissible variance
    const double s3 = in.sigma * in.sigma;
    const double s2 = s3 / (in.m * in.m);  // Lemma 4.4.2: sigma_2 = sigma_3 / m
    r.sigma_eff_required = std::sqrt(t);
    r.bound = s3 == 0.0 ? 0.0 : s2 * s3 / (t * (t + s2));
  }

  r.n_unclamped = smallest_integer_above(r.bound);
  r.n_min = r.n_unclamped;
  if (r.n_min < r.observable_min) {
    r.n_min = r.observable_min;
    r.clamped = true;
    r.clamp_reason = in.dims == 2 ? "a 2D group needs at least 3 non-collinear agents to observe [z, grad z]"
                                  : (in.require_curvature
                                         ? "the Ch. VII curvature estimate needs N >= 6"
                                         : "a 3D group needs at least 4 non-coplanar agents to observe [z, grad z]");
  }
  if (in.dims == 3 && in.require_curvature && r.n_min == 7) {
    r.n_min = 8;
    r.clamped = true;
    r.clamp_reason = "Prop. 7.2.4: a symmetric layout of 7 agents makes the curvature estimate singular";
  }

  // The numerical check builds N x N matrices: it runs for the group sizes a swarm forms, and
  // beyond that p1_numerical stays -1 (a bound of thousands, from a step barely above epsilon,
  // would need about 80 GB).
  if (in.variant == NminVariant::Exact && in.sigma > 0.0)
    r.p1_closed_form = posterior_field_variance(r.n_min, in.sigma / in.m, in.sigma);
  if (in.variant == NminVariant::Exact && in.sigma > 0.0 && r.n_min <= kNminNumericalCheckMax) {
    const double sw = in.sigma, sv = in.sigma / in.m;
    // Numerical Riccati for the actual formation (its size decides, not the formula's).
    MatX offsets = in.formation && in.formation->cols() == r.n_min
                       ? *in.formation
                       : default_formation(r.n_min, in.dims, in.radius, in.require_curvature);
    if (offsets.rows() == in.dims) {
      const MatX c = observation_matrix_from_offsets(offsets);
      const auto ns = c.cols();
      auto ss = kalman_steady_state(MatX::Identity(ns, ns), c, sv * sv * MatX::Identity(ns, ns),
                                    sw * sw * MatX::Identity(c.rows(), c.rows()));
      if (ss) r.p1_numerical = ss->posterior(0, 0);
    }
  }
  return r;
}

Expected<NminFromPath> nmin_from_path(const VecX& readings, const MatX& path, double grad_norm_estimate,
                                      NminInput params, NoiseEstimator estimator, const DetrendOptions& detrend,
                                      DeltaZEstimate delta_z, int delta_z_window) {
  if (path.cols() < 2 || path.cols() != readings.size())
    return bad("nmin_from_path needs one path point per reading and at least two of them");
  auto noise = estimate_noise_variance(readings, path, estimator, detrend);
  if (!noise) return noise.error();
  const double step = (path.col(path.cols() - 1) - path.col(path.cols() - 2)).norm();
  params.sigma = std::sqrt(noise->variance);
  const Eigen::Index last = readings.size() - 1;
  switch (delta_z) {
    case DeltaZEstimate::StepTimesGradient: params.delta_z = delta_z_estimate(step, grad_norm_estimate); break;
    case DeltaZEstimate::ReadingDifference: params.delta_z = std::fabs(readings[last] - readings[last - 1]); break;
    case DeltaZEstimate::DifferenceRms: params.delta_z = difference_rms(readings, delta_z_window); break;
  }
  auto r = compute_nmin(params);
  if (!r) {
    Error e = r.error();
    e.message += " (sigma from " + std::string(to_string(estimator)) + ", |dz| from " + to_string(delta_z) + ")";
    return e;
  }
  return NminFromPath{*r, *noise, params.delta_z};
}

std::vector<int> nearest_group(const MatX& positions, int self, int n_min) {
  const int n = static_cast<int>(positions.cols());
  if (self < 0 || self >= n) return {};
  std::vector<int> others;
  for (int i = 0; i < n; ++i)
    if (i != self) others.push_back(i);
  std::stable_sort(others.begin(), others.end(), [&](int a, int b) {
    return (positions.col(a) - positions.col(self)).squaredNorm() <
           (positions.col(b) - positions.col(self)).squaredNorm();
  });
  std::vector<int> group{self};
  for (int i = 0; i < n_min - 1 && i < static_cast<int>(others.size()); ++i) group.push_back(others[i]);
  return group;
}

}  // namespace swarm::core
