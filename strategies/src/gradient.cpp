#include "swarm/strategies/gradient.hpp"

namespace swarm::strategies {

std::optional<Vec3> gradient_from_three(const Vec3& r0, double y0, const Vec3& r1, double y1, const Vec3& r2, double y2,
                                        double singular_tol) {
  // eq. (50)-(51): [r0 - r1; r1 - r2] g = [y0 - y1; y1 - y2]. In 3D the two moves span a plane;
  // we solve in that plane (minimum-norm solution), which is what two readings can tell.
  const Vec3 d1 = r0 - r1;
  const Vec3 d2 = r1 - r2;
  const double n1 = d1.norm(), n2 = d2.norm();
  if (n1 == 0.0 || n2 == 0.0) return std::nullopt;
  const double cross = d1.cross(d2).norm();  // |det R| in 2D
  if (cross < singular_tol * n1 * n2) return std::nullopt;
  Eigen::Matrix<double, 2, 3> R;
  R.row(0) = d1.transpose();
  R.row(1) = d2.transpose();
  const Eigen::Vector2d dy(y0 - y1, y1 - y2);
  // g = R^T (R R^T)^-1 dy; R R^T is 2x2 SPD when the moves are not parallel.
  const Eigen::Matrix2d RRt = R * R.transpose();
  const Eigen::Vector2d lambda = RRt.ldlt().solve(dy);
  return Vec3(R.transpose() * lambda);
}

Vec3 gradient_along_move(const Vec3& r0, double y0, const Vec3& r1, double y1) {
  const Vec3 d = r0 - r1;
  const double n2 = d.squaredNorm();
  if (n2 == 0.0) return Vec3::Zero();
  return (y0 - y1) / n2 * d;  // eq. (52), first term
}

Vec3 GradientSeeker::random_direction() { return Vec3(rng_.normal(), rng_.normal(), dims_ == 3 ? rng_.normal() : 0.0); }

Vec3 GradientSeeker::estimate(const std::deque<PointReading>& history) {
  const std::size_t n = history.size();
  if (n >= 3) {
    const auto& a = history[n - 1];
    const auto& b = history[n - 2];
    const auto& c = history[n - 3];
    if (auto g = gradient_from_three(a.position, a.value, b.position, b.value, c.position, c.value, p_.singular_tol))
      return *g;
  }
  if (n >= 2) {
    // eq. (52): R singular (or only two readings): derivative along the move plus a perturbation
    // that bends the path so that eq. (50)-(51) become solvable again.
    const auto& a = history[n - 1];
    const auto& b = history[n - 2];
    const Vec3 along = gradient_along_move(a.position, a.value, b.position, b.value);
    return along + Vec3(p_.perturbation * random_direction());
  }
  return Vec3::Zero();
}

Vec3 GradientSeeker::move(const std::deque<PointReading>& history) {
  const Vec3 g = estimate(history);
  if (history.size() >= 2 && g.norm() > 0.0) {
    last_gradient_ = g;
    return -p_.step * g / g.norm();  // eq. (49)
  }
  const Vec3 d = random_direction();
  if (d.norm() > 0.0) return p_.step * d / d.norm();
  return Vec3::Zero();
}

}  // namespace swarm::strategies
