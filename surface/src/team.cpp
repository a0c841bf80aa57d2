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

SurfaceTeam::SurfaceTeam(const scenario::SurfaceCurveSpec& spec, int n, const Vec3& centre,
                         const field::NoiseSpec& noise)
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

// The noise variance of each reading, evaluated at `y`: the filter's predicted readings, not the
// noisy readings themselves (with relative noise a reading's own value would weight the high
// readings less than the low ones and bias the filter's z and the curvature fit down).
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
    throw std::invalid_argument("surface team: " + std::to_string(y.size()) + " readings for " + std::to_string(n_) +
                                " agents");
  for (int i = 0; i < n_; ++i) pts_.col(i) = pos_[static_cast<std::size_t>(i)];
  auto geo = core::group_geometry<3>(pts_);
  VecX w;
  if (k_ == 0) {
    w = variances(VecX::Constant(n_, y.mean()));  // no prediction yet: the formation's mean reading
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
    kf_->predict(core::transition_matrix<3>(dr), core::hessian_input<3>(hess_, dr),
                 p_.q * core::Model3::Cov::Identity());
    w = variances(VecX(geo.c * kf_->state() + geo.d * core::hessian_vec<3>(hess_)));  // eq. (42)'s prediction
    (void)kf_->update(y, geo.c, geo.d, core::hessian_vec<3>(hess_), w);  // eq. (42); on error the prediction stands
  }
  const std::vector<Vec3>& pos = pos_;
  const std::uint64_t k = k_;
  const double zc = kf_->state()[0];
  const Vec3 grad = kf_->state().tail<3>();
  const double gnorm = grad.norm();
  if (gnorm > 1e-9) nhat_ = grad / gnorm;
  // The level z(r_c) of Gamma(r_c) (Alg. 7.2.1): a scalar Kalman filter on the centre agent's
  // readings, z_k = z_{k-1} + grad z . (r_c,k - r_c,k-1) with the filter's gradient (eq. (120)
  // integrated over the step) and the filter's process noise V. The single reading y_N of the
  // step is as noisy as each in-plane reading; subtracted from all three, its noise went whole
  // into c0, the mean curvature, whose sign decides which principal direction has the larger
  // |kappa| (on the cylinder, kappa^2 = 0: a c0 of the wrong sign swaps the lines of curvature).
  if (level_var_ < 0.0) {
    level_ = y[n_ - 1];
    level_var_ = w[n_ - 1];
  } else {
    level_ += level_grad_.dot(rc_ - prev_rc_);
    level_var_ += p_.q;
    const double gain = level_var_ / (level_var_ + w[n_ - 1]);
    level_ += gain * (y[n_ - 1] - level_);
    level_var_ *= 1.0 - gain;
  }
  level_grad_ = grad;
  // Alg. 7.2.1, the search along n: agent i's height below Gamma(r_c) is (y_i - z(r_c)) / |grad z|.
  // The heights of every step enter a fit of s(phi) = rho (a cos phi + b sin phi) + rho^2 / 2 (c0 +
  // c1 cos 2 phi + c2 sin 2 phi) in a tangent basis transported along the path (minimal rotation),
  // as a Kalman filter on [a, b, c0, c1, c2] with forgetting (1 - smoothing) on all five and the
  // tilt (a, b) a random walk as well: the tilt is the angle between the plane the agents were
  // placed in (the previous step's n) and the tangent plane, which moves with the filter's normal
  // by about sqrt(V) / |grad z| per step. Three agents at 120 degrees cannot tell a tilt from the
  // cos 2 phi part of the heights (the alternate sides of the formation separate them over two
  // steps), so a tilt held constant over the fit's memory aliases the normal's wander into the
  // principal direction. The readings' noise enters with its covariance: the in-plane agents' own
  // variances and that of the level's estimate, common to all three.
  ref1_ = tangent_part(ref1_, nhat_);
  if (ref1_.norm() < 1e-6) ref1_ = tangent_part(x1_, nhat_);
  ref1_.normalize();
  const Vec3 ref2 = nhat_.cross(ref1_);
  const double forget = 1.0 - p_.smoothing;
  const double g2 = std::max(gnorm * gnorm, 1e-18);
  fit_cov_ /= forget;
  fit_cov_(0, 0) += p_.q / g2;
  fit_cov_(1, 1) += p_.q / g2;
  MatX rows(m_, 5);
  VecX heights(m_);
  MatX noise = MatX::Constant(m_, m_, level_var_ / g2);
  for (int i = 0; i < m_; ++i) {
    const std::size_t j = static_cast<std::size_t>(parity_ * m_ + i);
    const Vec3 d = pos[static_cast<std::size_t>(i)] - rc_;
    const double rho = d.norm();
    const double ph = std::atan2(d.dot(ref2), d.dot(ref1_));        // angle in the transported basis
    slot_angle_[j] = std::atan2(d.dot(e2_), d.dot(e1_)) + orient_;  // body angle about x1
    slot_radius_[j] = rho;
    Eigen::Matrix<double, 5, 1> row;
    row << rho * std::cos(ph), rho * std::sin(ph), 0.5 * rho * rho, 0.5 * rho * rho * std::cos(2 * ph),
        0.5 * rho * rho * std::sin(2 * ph);
    rows.row(i) = row.transpose();
    heights[i] = -(y[i] - level_) / std::max(gnorm, 1e-9);  // of Gamma(r_c) above agent i
    noise(i, i) += w[i] / g2;
  }
  {
    const MatX innovation_cov = rows * fit_cov_ * rows.transpose() + noise;
    const MatX gain = fit_cov_ * rows.transpose() * innovation_cov.ldlt().solve(MatX::Identity(m_, m_));
    fit_ += gain * (heights - rows * fit_);
    const Eigen::Matrix<double, 5, 5> ikh = Eigen::Matrix<double, 5, 5>::Identity() - gain * rows;
    fit_cov_ = ikh * fit_cov_ * ikh.transpose() + gain * noise * gain.transpose();  // Joseph form
    fit_cov_ = (0.5 * (fit_cov_ + fit_cov_.transpose())).eval();
  }
  const Eigen::Matrix<double, 5, 1>& coef = fit_;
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
    if (ge)
      kappa_g_ = kgs_.push(ge->kappa_g_signed, p_.smoothing);  // running mean: one step's turn is mostly the mu term's
  }
  // eq. (151)-(154): the Hessian for the next filter step.
  const double h33 =
      h33s_.push(h33_from_normal_agents(y[n_ - 3], y[n_ - 1], y[n_ - 2], pos[static_cast<std::size_t>(n_ - 3)],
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
