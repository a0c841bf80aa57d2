#include "swarm/core/formation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace swarm::core {

MatX jacobi_orthonormal(int n) {
  MatX phi = MatX::Zero(n, n);
  if (n <= 0) return phi;
  phi.col(0).setConstant(1.0 / std::sqrt(static_cast<double>(n)));
  // q_j = sqrt(j/(j+1)) (r_{N-j} - mean of the last j agents): weights on agents (0-based)
  // N-1-j (+sqrt(j/(j+1))) and N-j .. N-1 (-1/sqrt(j (j+1))). Unit norm, orthogonal to the others.
  for (int j = 1; j < n; ++j) {
    const double jj = j;
    phi(n - 1 - j, j) = std::sqrt(jj / (jj + 1.0));
    for (int i = n - j; i < n; ++i) phi(i, j) = -1.0 / std::sqrt(jj * (jj + 1.0));
  }
  return phi;
}

MatX jacobi_transform(int n) {
  MatX psi = jacobi_orthonormal(n);
  if (n > 0) psi.col(0) /= std::sqrt(static_cast<double>(n));  // column 0 becomes 1/N: the centroid
  return psi;
}

MatX jacobi_inverse(int n) {
  MatX inv = jacobi_orthonormal(n).transpose();
  if (n > 0) inv.row(0) *= std::sqrt(static_cast<double>(n));
  return inv;
}

MatX to_jacobi(const MatX& positions) { return positions * jacobi_transform(static_cast<int>(positions.cols())); }

MatX from_jacobi(const MatX& jacobi) { return jacobi * jacobi_inverse(static_cast<int>(jacobi.cols())); }

FormationController::FormationController(const MatX& desired_offsets, FormationGains gains)
    : gains_(gains), n_(static_cast<int>(desired_offsets.cols())), dims_(static_cast<int>(desired_offsets.rows())) {
  const MatX j = to_jacobi(desired_offsets);
  q0_ = j.rightCols(std::max(0, n_ - 1));
}

Expected<MatX> FormationController::accelerations(const MatX& positions, const MatX& velocities,
                                                  const VecX& center_accel) const {
  if (positions.cols() != n_ || positions.rows() != dims_ || velocities.rows() != dims_ || velocities.cols() != n_ ||
      center_accel.size() != dims_)
    return make_error(ErrorCode::InvalidArgument,
                      "positions, velocities and centre acceleration must match the formation");
  const MatX q = to_jacobi(positions);
  const MatX dq = to_jacobi(velocities);
  MatX u(dims_, n_);
  u.col(0) = center_accel;
  for (int j = 1; j < n_; ++j) {
    VecX uj = -gains_.k1 * (q.col(j) - q0_.col(j - 1)) - gains_.k2 * dq.col(j);  // eq. (40)
    const double norm = uj.norm();
    if (norm > gains_.max_accel) uj *= gains_.max_accel / norm;
    u.col(j) = uj;
  }
  return from_jacobi(u);  // eq. (41) applied to accelerations (the transform is linear)
}

Expected<FormationController::Step> FormationController::step(const MatX& positions, const MatX& velocities,
                                                              const VecX& center_accel, double dt) const {
  if (!(dt > 0.0)) return make_error(ErrorCode::InvalidArgument, "dt must be > 0");
  auto acc = accelerations(positions, velocities, center_accel);
  if (!acc) return acc.error();
  Step s;
  s.accelerations = *acc;
  s.positions = positions + dt * velocities + 0.5 * dt * dt * s.accelerations;
  s.velocities = velocities + dt * s.accelerations;
  return s;
}

bool FormationController::stable_step(double dt) const {
  Eigen::Matrix2d f;
  f << 1.0 - 0.5 * gains_.k1 * dt * dt, dt - 0.5 * gains_.k2 * dt * dt, -gains_.k1 * dt, 1.0 - gains_.k2 * dt;
  return f.eigenvalues().cwiseAbs().maxCoeff() < 1.0;
}

double FormationController::shape_error(const MatX& positions) const {
  if (positions.cols() != n_ || n_ < 2) return 0.0;
  return (to_jacobi(positions).rightCols(n_ - 1) - q0_).squaredNorm();
}

Mat2X regular_polygon(int n, double radius, double phase) {
  Mat2X r(2, std::max(0, n));
  constexpr double kTwoPi = 6.28318530717958647692;
  for (int i = 0; i < n; ++i) {
    const double t = phase + kTwoPi * i / n;  // theta_i = 2 pi (i - 1) / N, Sec. 4.2.2
    r.col(i) << radius * std::cos(t), radius * std::sin(t);
  }
  if (n == 1) r.setZero();
  return r;
}

MatX line_formation(int n, double spacing, const VecX& direction) {
  MatX r(direction.size(), std::max(0, n));
  const VecX u = direction.norm() > 0.0 ? VecX(direction.normalized()) : VecX(direction);
  for (int i = 0; i < n; ++i) r.col(i) = (i - 0.5 * (n - 1)) * spacing * u;
  return r;
}

Expected<Mat3X> taubin_formation(int n, double radius, double axial, const Vec3& normal, const Vec3& tangent) {
  if (n < 5) return make_error(ErrorCode::NotObservable, "the layout of Fig. 38 needs N >= 5 (N - 3 >= 2 ring agents)");
  if (!(radius > 0.0) || !(axial > 0.0)) return make_error(ErrorCode::InvalidArgument, "radius and axial must be > 0");
  const Vec3 nz = normal.normalized();
  Vec3 t1 = tangent - tangent.dot(nz) * nz;
  if (t1.norm() < 1e-12) t1 = nz.unitOrthogonal();
  t1.normalize();
  const Vec3 t2 = nz.cross(t1);
  Mat3X r(3, n);
  const int ring = n - 3;
  constexpr double kTwoPi = 6.28318530717958647692;
  for (int i = 0; i < ring; ++i) {
    const double t = kTwoPi * i / ring;  // counter-clockwise about the normal
    r.col(i) = radius * (std::cos(t) * t1 + std::sin(t) * t2);
  }
  r.col(n - 3) = axial * nz;   // agent N-2
  r.col(n - 2) = -axial * nz;  // agent N-1
  r.col(n - 1).setZero();      // agent N at the centre r_c
  return r;
}

Mat3X six_agent_layout(double radius, double axial) { return *taubin_formation(6, radius, axial); }

bool taubin_layout_admissible(int n) { return n >= 6 && n != 7; }

Mat3X sphere_formation(int n, double radius) {
  Mat3X r(3, std::max(0, n));
  const double golden = 3.88322207745093315;  // pi (3 - sqrt(5))
  for (int i = 0; i < n; ++i) {
    const double z = n == 1 ? 0.0 : 1.0 - 2.0 * (i + 0.5) / n;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    r.col(i) << radius * rho * std::cos(golden * i), radius * rho * std::sin(golden * i), radius * z;
  }
  if (n > 0) r = r.colwise() - r.rowwise().mean();
  return r;
}

}  // namespace swarm::core
