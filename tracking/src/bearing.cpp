// Bearings, the EKF and the Fisher information (thesis Sec. 6.4.1-6.4.3.1, eq. (103)-(115)).
#include <cmath>

#include "swarm/field/target.hpp"
#include "swarm/tracking/tracking.hpp"

namespace swarm::tracking {

// One definition of the angle conventions, shared with the world that hands out the bearings.
double wrap_angle(double a) { return field::wrap_pi(a); }

double bearing(const Vec2& target, const Vec2& agent) { return field::bearing_to(target, agent); }  // eq. (103)

VecX bearings(const Vec4& s, const std::vector<Vec2>& agents) {
  VecX h(static_cast<Eigen::Index>(agents.size()));
  for (std::size_t i = 0; i < agents.size(); ++i) h[static_cast<Eigen::Index>(i)] = bearing(s.head<2>(), agents[i]);
  return h;  // eq. (104)
}

MatX4 bearing_jacobian(const Vec4& s, const std::vector<Vec2>& agents) {
  MatX4 h = MatX4::Zero(static_cast<Eigen::Index>(agents.size()), 4);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const double dx = s.x() - agents[i].x();
    const double dy = s.y() - agents[i].y();
    const double d2 = dx * dx + dy * dy;
    const auto r = static_cast<Eigen::Index>(i);
    h(r, 0) = -dy / d2;  // eq. (107)
    h(r, 1) = dx / d2;
  }
  return h;
}

Mat4 transition(double T) {
  Mat4 f = Mat4::Identity();
  f(0, 2) = T;  // eq. (106)
  f(1, 3) = T;
  return f;
}

Mat4 process_noise(double T, double sigma_v) {
  Eigen::Matrix<double, 4, 2> g = Eigen::Matrix<double, 4, 2>::Zero();
  g(0, 0) = g(1, 1) = 0.5 * T * T;
  g(2, 0) = g(3, 1) = T;
  return sigma_v * sigma_v * g * g.transpose();
}

Expected<Vec2> triangulate(const std::vector<Vec2>& agents, const VecX& theta) {
  if (agents.size() < 2 || static_cast<std::size_t>(theta.size()) != agents.size())
    return make_error(ErrorCode::InvalidArgument, "triangulation needs >= 2 agents and one bearing each");
  Mat2 a = Mat2::Zero();
  Vec2 b = Vec2::Zero();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const double t = theta[static_cast<Eigen::Index>(i)];
    const Vec2 n(-std::sin(t), std::cos(t));
    a += n * n.transpose();
    b += n * n.dot(agents[i]);
  }
  // The smaller eigenvalue of a is sin^2 of the spread of the bearing lines (for two lines).
  const Eigen::SelfAdjointEigenSolver<Mat2> es(a);
  if (es.eigenvalues()[0] < 1e-6 * es.eigenvalues()[1] || es.eigenvalues()[1] <= 0.0)
    return make_error(ErrorCode::Singular, "bearing lines are (nearly) parallel: no position fix");
  return Vec2(a.ldlt().solve(b));
}

void BearingEkf::predict(const Mat4& f, const Mat4& q) {
  s_ = f * s_;  // eq. (108), s^-
  p_ = f * p_ * f.transpose() + q;
  p_ = 0.5 * (p_ + p_.transpose());
}

Status BearingEkf::update(const std::vector<Vec2>& agents, const VecX& y, double sigma_w) {
  const auto n = static_cast<Eigen::Index>(agents.size());
  if (n == 0 || y.size() != n || !(sigma_w > 0.0))
    return make_error(ErrorCode::InvalidArgument, "EKF update needs one bearing per agent and sigma_w > 0");
  for (const auto& a : agents)
    if ((s_.head<2>() - a).squaredNorm() < 1e-18)
      return make_error(ErrorCode::Singular, "the target estimate sits on an agent: bearing undefined");
  const MatX4 h = bearing_jacobian(s_, agents);  // H at s^-
  VecX innov = y - bearings(s_, agents);
  for (Eigen::Index i = 0; i < n; ++i) innov[i] = wrap_angle(innov[i]);
  const MatX r = sigma_w * sigma_w * MatX::Identity(n, n);
  const MatX s = h * p_ * h.transpose() + r;
  const Eigen::LDLT<MatX> ldlt(s);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || (ldlt.vectorD().array() <= 0.0).any())
    return make_error(ErrorCode::NotPositiveDefinite, "innovation covariance H P H^T + R is not positive definite");
  // K = P^- H^T S^-1  (eq. (108)), via S K^T = H P^-.
  const Eigen::Matrix<double, 4, Eigen::Dynamic> k = ldlt.solve(h * p_).transpose();
  const Mat4 ikh = Mat4::Identity() - k * h;
  s_ = s_ + k * innov;
  p_ = ikh * p_ * ikh.transpose() + k * r * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
  return ok_status();
}

double BearingEkf::nees(const Vec4& truth) const {
  const Vec4 e = truth - s_;
  return e.dot(p_.ldlt().solve(e));
}

BearingEkf fuse(const BearingEkf& a, const BearingEkf& b) {
  // Covariance intersection, omega = 1/2: P^-1 = (Pa^-1 + Pb^-1) / 2, s = P (Pa^-1 sa + Pb^-1 sb) / 2.
  const Mat4 ia = a.covariance().ldlt().solve(Mat4::Identity());
  const Mat4 ib = b.covariance().ldlt().solve(Mat4::Identity());
  const Mat4 info = 0.5 * (ia + ib);
  const Eigen::LDLT<Mat4> l(info);
  Mat4 p = l.solve(Mat4::Identity());
  p = 0.5 * (p + p.transpose());
  const Vec4 s = l.solve(0.5 * (ia * a.state() + ib * b.state()));
  return BearingEkf(s, p);
}

Mat4 fisher_information(const Vec2& target, const std::vector<Vec2>& agents, double sigma_w) {
  Vec4 s = Vec4::Zero();
  s.head<2>() = target;
  const MatX4 h = bearing_jacobian(s, agents);
  return h.transpose() * h / (sigma_w * sigma_w);  // eq. (111), R = sigma_w^2 I
}

Mat2 fisher_position(const std::vector<double>& theta, const std::vector<double>& d, double sigma_w) {
  Mat2 m = Mat2::Zero();
  for (std::size_t i = 0; i < theta.size(); ++i) {
    const double w = 1.0 / (d[i] * d[i]);
    const double st = std::sin(theta[i]), ct = std::cos(theta[i]);
    m(0, 0) += w * st * st;  // eq. (115)
    m(0, 1) -= w * 0.5 * std::sin(2.0 * theta[i]);
    m(1, 1) += w * ct * ct;
  }
  m(1, 0) = m(0, 1);
  return m / (sigma_w * sigma_w);
}

}  // namespace swarm::tracking
