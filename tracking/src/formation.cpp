// The Fisher-information-optimal formation and group motion (thesis Sec. 6.4.3, eq. (116)-(119)).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "swarm/tracking/tracking.hpp"

namespace swarm::tracking {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

Vec2 optimality_residual(const std::vector<double>& theta, const std::vector<double>& d) {
  Vec2 r = Vec2::Zero();
  for (std::size_t i = 0; i < theta.size(); ++i) {
    const double w = 1.0 / (d[i] * d[i]);
    r.x() += w * std::sin(2.0 * theta[i]);  // eq. (116), first
    r.y() += w * std::cos(2.0 * theta[i]);  // eq. (116), second
  }
  return r;
}

bool optimal_formation_exists(const std::vector<double>& d) {
  if (d.size() < 2) return false;
  double total = 0.0;
  for (double di : d) total += 1.0 / (di * di);
  for (double dj : d)
    if (1.0 / (dj * dj) > total - 1.0 / (dj * dj) + 1e-12 * total) return false;
  return true;
}

Expected<std::vector<double>> optimal_bearings(const std::vector<double>& d, double heading, bool one_side) {
  const std::size_t n = d.size();
  if (n < 2) return make_error(ErrorCode::InvalidArgument, "an optimal bearing formation needs N >= 2 agents");
  for (double di : d)
    if (!(di > 0.0) || !std::isfinite(di)) return make_error(ErrorCode::InvalidArgument, "ranges d_i must be > 0");
  if (!optimal_formation_exists(d))
    return make_error(ErrorCode::Infeasible,
                      "eq. (116) has no solution: some 1/d_j^2 exceeds the sum of the others (Sec. 6.4.3.1)");
  std::vector<double> w(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += (w[i] = 1.0 / (d[i] * d[i]));
  // phi_i = 2 theta_i; solve sum w_i (cos phi_i, sin phi_i) = 0 by minimum-norm Newton steps.
  Eigen::VectorXd phi(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) phi[static_cast<Eigen::Index>(i)] = 2.0 * kPi * static_cast<double>(i) / n;
  bool converged = false;
  for (int it = 0; it < 200; ++it) {
    Vec2 r = Vec2::Zero();
    Eigen::Matrix<double, 2, Eigen::Dynamic> j(2, static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      r += w[i] * Vec2(std::cos(phi[k]), std::sin(phi[k]));
      j(0, k) = -w[i] * std::sin(phi[k]);
      j(1, k) = w[i] * std::cos(phi[k]);
    }
    if (r.norm() < 1e-14 * total) {
      converged = true;
      break;
    }
    const Mat2 jjt = j * j.transpose();
    if (std::abs(jjt.determinant()) < 1e-24 * total * total * total * total) {
      // A degenerate start (all phi aligned): perturb deterministically.
      for (Eigen::Index k = 0; k < phi.size(); ++k) phi[k] += 0.1 * static_cast<double>(k + 1);
      continue;
    }
    Eigen::VectorXd step = j.transpose() * jjt.ldlt().solve(r);
    const double mx = step.cwiseAbs().maxCoeff();
    if (mx > 0.5) step *= 0.5 / mx;  // damped
    phi -= step;
  }
  if (!converged) return make_error(ErrorCode::NotConverged, "eq. (116): Newton iteration did not converge");
  std::vector<double> theta(n);
  for (std::size_t i = 0; i < n; ++i) theta[i] = 0.5 * phi[static_cast<Eigen::Index>(i)];
  if (!one_side) {
    for (double& t : theta) t = wrap_angle(t + heading);
    return theta;
  }
  // Flip every agent to the group's side: theta_i in [-pi/2, pi/2) (mod pi), sort, then rotate so
  // that the fan is centred on the heading (mean of the extreme bearings = 0 before rotation).
  for (double& t : theta) {
    t = std::remainder(t, kPi);  // [-pi/2, pi/2]
    if (t >= kPi / 2) t -= kPi;
  }
  // Choose the cut of the circle (mod pi) that makes the fan narrowest (after the largest gap);
  // agent i keeps its own bearing (the ranges d_i belong to it).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&theta](std::size_t a, std::size_t b) { return theta[a] < theta[b]; });
  std::size_t cut = 0;
  double best_gap = theta[order.front()] + kPi - theta[order.back()];
  for (std::size_t i = 1; i < n; ++i)
    if (theta[order[i]] - theta[order[i - 1]] > best_gap) {
      best_gap = theta[order[i]] - theta[order[i - 1]];
      cut = i;
    }
  std::vector<double> fan = theta;
  for (std::size_t i = 0; i < cut; ++i) fan[order[i]] += kPi;  // before the cut: one turn (mod pi) on
  const double lo = theta[order[cut]], hi = fan[order[(cut + n - 1) % n]];
  const double mid = 0.5 * (lo + hi);
  for (double& t : fan) t = wrap_angle(t - mid + heading);
  return fan;
}

std::vector<double> perpendicular_pair(double heading) {
  return {wrap_angle(heading - kPi / 4), wrap_angle(heading + kPi / 4)};
}

Expected<std::vector<Vec2>> formation_slots(const Vec2& target, const Vec2& centre, int n) {
  if (n < 2) return make_error(ErrorCode::InvalidArgument, "a tracking group needs >= 2 agents");
  const Vec2 rel = target - centre;
  const double dist = rel.norm();
  if (dist < 1e-12) return make_error(ErrorCode::Singular, "group centre on the target estimate: no heading");
  const double heading = std::atan2(rel.y(), rel.x());
  const auto th = n == 2 ? Expected<std::vector<double>>(perpendicular_pair(heading))
                         : optimal_bearings(std::vector<double>(static_cast<std::size_t>(n), 1.0), heading, true);
  if (!th) return th.error();
  Vec2 mean = Vec2::Zero();
  for (double t : *th) mean += Vec2(std::cos(t), std::sin(t));
  mean /= n;  // points along the heading, |mean| = mean of cos(theta_i - heading) > 0
  const double rho = dist / mean.norm();
  std::vector<Vec2> slots;
  for (double t : *th) slots.emplace_back(target - rho * Vec2(std::cos(t), std::sin(t)));
  return slots;
}

double tracking_cost(const Vec2& rc, const Vec2& rt, const Mat2& m) {
  const Vec2 e = rc - rt;
  return 0.5 * e.dot(m * e);  // eq. (117)
}

Vec2 group_step(const Vec2& rc, const Vec2& rt, double v) {
  const Vec2 e = rc - rt;
  const double dist = e.norm();
  if (dist <= v) return rt;
  return rc - e / dist * v;  // eq. (119)
}

}  // namespace swarm::tracking
