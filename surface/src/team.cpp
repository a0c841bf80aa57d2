// The formation of a 3D level-surface curve tracking swarm (thesis Sec. 7.4); see team.hpp. The
// comments on the curvature fit are in episode.hpp and below.
#include "swarm/surface/team.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::surface {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

// Running mean with weight beta, plain mean for the first 1/beta samples.
double SurfaceTeam::Smoother::push(double x, double beta) {
  ++count;
  const double w = std::max(beta, 1.0 / static_cast<double>(count));
  value += w * (x - value);
  return value;
}

SurfaceTeam::SurfaceTeam(const scenario::SurfaceCurveSpec& spec, int n, const Vec3& centre, const field::NoiseSpec& noise)
    : p_(spec), n_(n), m_(in_plane_count(n)), noise_(noise), rc_(centre), pts_(3, n) {
  const auto layout = fig38_layout(n, p_.side, p_.normal_offset, p_.symmetric);
  if (!layout) throw std::invalid_argument(layout.error().message);
  layout_ = *layout;
  slot_angle_.assign(static_cast<std::size_t>(2 * m_), 0.0);
  slot_radius_.assign(static_cast<std::size_t>(2 * m_), 0.0);
  history_ = {rc_, rc_, rc_};
  // k = 0: the world-axes layout, whose readings give the first [z, grad z] by least squares
  // (the agents are not coplanar), which orients everything that follows.
  pos_ = place(rc_, Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ());
}

std::vector<Vec3> SurfaceTeam::place(const Vec3& c, const Vec3& e1, const Vec3& e2, const Vec3& e3) const {
  std::vector<Vec3> pos;
  for (const auto& o : layout_) pos.emplace_back(c + o.x() * e1 + o.y() * e2 + o.z() * e3);
  return pos;
}

VecX SurfaceTeam::variances(const VecX& y) const {
  VecX w(y.size());
  for (Eigen::Index i = 0; i < y.size(); ++i) w[i] = p_.w > 0.0 ? p_.w : std::max(noise_.variance(y[i], k_), 1e-6);
  return w;
}

void SurfaceTeam::top_of_step() {
  // Formation about rc, turned `orientation` from the principal direction x1 about nhat. Sec. 7.4:
  // agent 1 at pi/8 from the estimated principal direction, on alternate sides (+pi/8 on even
  // steps, -pi/8 on odd ones; see the slot fit in step()).
  x1_ = tangent_part(x1_, nhat_).normalized();
  x2e_ = nhat_.cross(x1_);
  parity_ = static_cast<int>(k_ % 2);
  orient_ = parity_ == 0 ? p_.orientation : -p_.orientation;
  e1_ = std::cos(orient_) * x1_ + std::sin(orient_) * x2e_;
  e2_ = nhat_.cross(e1_);
  prev_rc_ = history_[1];
}

void SurfaceTeam::step(const VecX& y) {
  if (y.size() != n_)
    throw std::invalid_argument("surface team: " + std::to_string(y.size()) + " readings for " + std::to_string(n_) + " agents");
  for (int i = 0; i < n_; ++i) pts_.col(i) = pos_[static_cast<std::size_t>(i)];
  auto geo = core::group_geometry<3>(pts_);
  const VecX w = variances(y);
  if (k_ == 0) {
    const MatX cw = geo.c.transpose() * w.cwiseInverse().asDiagonal() * geo.c;
    const core::Model3::State s0 = cw.ldlt().solve(geo.c.transpose() * w.cwiseInverse().asDiagonal() * y);
    kf_.emplace(s0, p_.p0 * core::Model3::Cov::Identity());
    (void)kf_->update(y, geo.c, geo.d, core::hessian_vec<3>(Mat3::Zero()), w);
    nhat_ = kf_->state().tail<3>().normalized();
    // The centre's natural frame: X1 in the tangent plane, start_direction_deg above the horizontal.
    Vec3 horiz = Vec3::UnitZ().cross(nhat_);
    if (horiz.norm() < 1e-6) horiz = Vec3::UnitX();
    horiz.normalize();
    const Vec3 up = nhat_.cross(horiz).normalized();
    const double a0 = p_.start_direction_deg * kPi / 180.0;
    nat_.a = (std::cos(a0) * horiz + std::sin(a0) * up).normalized();
    nat_.c = nhat_;  // any normal completing the frame (parallel transported from here on)
    nat_.b = nat_.c.cross(nat_.a);
    x1_ = horiz;  // principal direction estimate until Taubin has one
    last_grad_ = kf_->state().tail<3>().norm();
    top_of_step();
  } else {
    const Vec3 dr = rc_ - prev_rc_;
    kf_->predict(core::transition_matrix<3>(dr), core::hessian_input<3>(hess_, dr), p_.q * core::Model3::Cov::Identity());
    (void)kf_->update(y, geo.c, geo.d, core::hessian_vec<3>(hess_), w);  // eq. (42); on error the prediction stands
  }
  const std::vector<Vec3>& pos = pos_;
  const std::uint64_t k = k_;
  const double zc = kf_->state()[0];
  const Vec3 grad = kf_->state().tail<3>();
  const double gnorm = grad.norm();
  if (gnorm > 1e-9) nhat_ = grad / gnorm;
  // Alg. 7.2.1, the search along n: agent i's height below the level surface Gamma(r_c) of the
  // centre agent's reading is (y_i - y_N) / |grad z|, accumulated over steps with forgetting in a
  // least-squares fit of s(phi) = rho (a cos phi + b sin phi) + rho^2 / 2 (c0 + c1 cos 2 phi +
  // c2 sin 2 phi) in a tangent basis transported along the path (minimal rotation).
  ref1_ = tangent_part(ref1_, nhat_);
  if (ref1_.norm() < 1e-6) ref1_ = tangent_part(x1_, nhat_);
  ref1_.normalize();
  const Vec3 ref2 = nhat_.cross(ref1_);
  const double forget = 1.0 - p_.smoothing;
  info_ *= forget;
  rhs_ *= forget;
  for (int i = 0; i < m_; ++i) {
    const std::size_t j = static_cast<std::size_t>(parity_ * m_ + i);
    const Vec3 d = pos[static_cast<std::size_t>(i)] - rc_;
    const double rho = d.norm();
    const double ph = std::atan2(d.dot(ref2), d.dot(ref1_));  // angle in the transported basis
    slot_angle_[j] = std::atan2(d.dot(e2_), d.dot(e1_)) + orient_;  // body angle about x1
    slot_radius_[j] = rho;
    Eigen::Matrix<double, 5, 1> row;
    row << rho * std::cos(ph), rho * std::sin(ph), 0.5 * rho * rho, 0.5 * rho * rho * std::cos(2 * ph),
        0.5 * rho * rho * std::sin(2 * ph);
    const double surface_height = -(y[i] - y[n_ - 1]) / std::max(gnorm, 1e-9);  // of Gamma(r_c) above agent i
    info_ += row * row.transpose();
    rhs_ += row * surface_height;
  }
  // The model's coefficients (a tiny ridge keeps the first steps, with too few directions, finite).
  const Eigen::Matrix<double, 5, 1> coef = (info_ + 1e-6 * Eigen::Matrix<double, 5, 5>::Identity()).ldlt().solve(rhs_);
  auto model_height = [&](double body_angle, double rho) {  // tilt-free height at a body angle
    const Vec3 dir = std::cos(body_angle - orient_) * e1_ + std::sin(body_angle - orient_) * e2_;
    const double ph = std::atan2(dir.dot(ref2), dir.dot(ref1_));
    return 0.5 * rho * rho * (coef[2] + coef[3] * std::cos(2 * ph) + coef[4] * std::sin(2 * ph));
  };
  const bool have_fit = k >= 1;
  std::vector<Vec3> surf, plane;
  for (int j = 0; j < (have_fit ? 2 * m_ : m_); ++j) {
    const std::size_t js = static_cast<std::size_t>(have_fit ? j : parity_ * m_ + j);
    const double ph = slot_angle_[js], rho = slot_radius_[js];
    const Vec3 dir = std::cos(ph - orient_) * e1_ + std::sin(ph - orient_) * e2_;  // body angle ph about x1
    const Vec3 rj = rc_ + rho * dir;
    const double sj = model_height(ph, rho);
    plane.push_back(rj);
    surf.push_back(rj + sj * nhat_);
  }
  // Alg. 7.2.1 wants the points counter-clockwise about n (S.1 faces).
  {
    std::vector<std::size_t> order(plane.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto ang = [&](std::size_t i) {
      const Vec3 d = plane[i] - rc_;
      return std::atan2(d.dot(x2e_), d.dot(x1_));
    };
    std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return ang(l) < ang(r); });
    std::vector<Vec3> p2, s2;
    for (auto i : order) {
      p2.push_back(plane[i]);
      s2.push_back(surf[i]);
    }
    plane.swap(p2);
    surf.swap(s2);
  }
  const auto te = taubin_estimate(rc_, plane, surf, nhat_);
  double kn = 0.0, k1n = 0.0;
  if (te) {
    kn = te->kappa1;
    k1n = te->kappa2;
    if (te->directions_unique) x1_ = te->t1;
  }
  x1_ = tangent_part(x1_, nhat_).normalized();
  if (x1_.dot(nat_.a) < 0.0) x1_ = -x1_;
  const Vec3 x2 = nhat_.cross(x1_);
  // Alg. 7.2.3 with the planned next position.
  const Vec3 next = rc_ + p_.speed * nat_.a;
  if (k >= 2) {
    const auto ge = geodesic_curvature(history_[0], history_[1], rc_, next, kn, x2);
    if (ge) kappa_g_ = kgs_.push(ge->kappa_g_signed, p_.smoothing);  // running mean: one step's turn is mostly the mu term's
  }
  // eq. (151)-(154): the Hessian for the next filter step.
  const double h33 = h33s_.push(h33_from_normal_agents(y[n_ - 3], y[n_ - 1], y[n_ - 2], pos[static_cast<std::size_t>(n_ - 3)],
                                                       pos[static_cast<std::size_t>(n_ - 1)], pos[static_cast<std::size_t>(n_ - 2)]),
                                p_.smoothing);
  const double dgrad = k > 0 ? dgs_.push((gnorm - last_grad_) / p_.speed, p_.smoothing) : 0.0;
  last_grad_ = gnorm;
  hess_ = hessian_from_curvatures(x1_, x2, nhat_, gnorm, kn, k1n, 0.0, dgrad, 0.0, h33);

  last_.k = k;
  last_.centre = rc_;
  last_.agents = pos;
  last_.estimated_value = zc;
  last_.gradient = grad;
  last_.covariance = kf_->covariance();
  last_.hessian = hess_;
  last_.normal = nhat_;
  last_.x1 = x1_;
  last_.kappa1 = kn;
  last_.kappa2 = k1n;
  last_.kappa_g = kappa_g_;

  // eq. (130) and one step of eq. (121).
  SteeringInput in;
  in.curve = Frame{x1_, x2, nhat_};
  in.natural = nat_;
  in.alpha = x1_.dot(nat_.a);
  in.kappa_n = kn;
  in.kappa_g = kappa_g_;
  in.f = level_feedback(zc, p_.level, p_.level_gain);
  in.grad_norm = gnorm;
  in.mu = p_.mu;
  const auto u = steering_control(in);
  history_[0] = history_[1];
  history_[1] = rc_;
  advance(rc_, nat_, u ? *u : SteeringControl{}, p_.speed);
  history_[2] = rc_;

  // The next step's formation.
  ++k_;
  top_of_step();
  pos_ = place(rc_, e1_, e2_, nhat_);
}

}  // namespace swarm::surface
