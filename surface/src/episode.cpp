// In-process 3D level-surface curve tracking episode (thesis Sec. 7.4); see episode.hpp.
#include "swarm/surface/episode.hpp"

#include <cmath>
#include <stdexcept>

#include "swarm/core/kalman.hpp"
#include "swarm/core/random.hpp"
#include "swarm/field/field.hpp"
#include "swarm/field/noise.hpp"

namespace swarm::surface {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kReadingStream = 0x5355524641ULL;  // "SURFA"

using Points3 = core::Model3::Points;

// Running mean with weight beta, plain mean for the first 1/beta samples.
struct Smoother {
  double value = 0.0;
  std::uint64_t count = 0;
  double push(double x, double beta) {
    ++count;
    const double w = std::max(beta, 1.0 / static_cast<double>(count));
    value += w * (x - value);
    return value;
  }
};

Vec3 tangent_part(const Vec3& v, const Vec3& n) { return v - v.dot(n) * n; }

double signed_angle_deg(const Vec3& from, const Vec3& to, const Vec3& n) {
  double a = std::atan2(from.cross(to).dot(n), from.dot(to));  // (-pi, pi]
  // Directions, not vectors: fold to (-pi/2, pi/2].
  if (a > kPi / 2) a -= kPi;
  if (a <= -kPi / 2) a += kPi;
  return a * 180.0 / kPi;
}

}  // namespace

SurfaceEpisode run_episode(const scenario::Scenario& s, std::uint64_t seed) {
  if (s.strategy.type != "surface_curve")
    throw std::invalid_argument("surface::run_episode needs strategy type surface_curve, not " + s.strategy.type);
  const auto field = field::make_field(s.world.field);
  if (field->dims() != 3) throw std::invalid_argument("surface_curve needs a 3D field, not " + field->kind());
  const scenario::SurfaceCurveSpec& p = s.strategy.surface;
  const int n = s.agents.count;
  const auto layout = fig38_layout(n, p.side, p.normal_offset, p.symmetric);
  if (!layout) throw std::invalid_argument(layout.error().message);
  const int m = in_plane_count(n);
  const field::NoiseModel noise(s.world.noise);

  // Start: the centre at the mean of the scenario's start positions.
  Vec3 rc = Vec3::Zero();
  for (const auto& a : scenario::start_positions(s, n)) rc += a;
  rc /= n;

  auto readings_at = [&](const std::vector<Vec3>& pos, std::uint64_t k) {
    VecX y(static_cast<Eigen::Index>(pos.size()));
    for (std::size_t i = 0; i < pos.size(); ++i) {
      Rng rng(derive_seed(seed, {kReadingStream, static_cast<std::uint64_t>(i), k}));
      y[static_cast<Eigen::Index>(i)] = noise.sample(field->value(pos[i]), k, rng);
    }
    return y;
  };
  auto place = [&](const Vec3& c, const Vec3& e1, const Vec3& e2, const Vec3& e3) {
    std::vector<Vec3> pos;
    for (const auto& o : *layout) pos.emplace_back(c + o.x() * e1 + o.y() * e2 + o.z() * e3);
    return pos;
  };
  auto variances = [&](const VecX& y, std::uint64_t k) {
    VecX w(y.size());
    for (Eigen::Index i = 0; i < y.size(); ++i)
      w[i] = p.w > 0.0 ? p.w : std::max(noise.variance(y[i], k), 1e-6);
    return w;
  };

  // k = 0: readings in the world-axes layout give the first [z, grad z] by least squares (the
  // six agents are not coplanar), which orients everything that follows.
  std::vector<Vec3> pos = place(rc, Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ());
  Points3 pts(3, n);
  for (int i = 0; i < n; ++i) pts.col(i) = pos[static_cast<std::size_t>(i)];
  VecX y = readings_at(pos, 0);
  auto geo = core::group_geometry<3>(pts);
  VecX w = variances(y, 0);
  const MatX cw = geo.c.transpose() * w.cwiseInverse().asDiagonal() * geo.c;
  const core::Model3::State s0 = cw.ldlt().solve(geo.c.transpose() * w.cwiseInverse().asDiagonal() * y);
  core::CooperativeKalman<3> kf(s0, p.p0 * core::Model3::Cov::Identity());
  (void)kf.update(y, geo.c, geo.d, core::hessian_vec<3>(Mat3::Zero()), w);

  Vec3 nhat = kf.state().tail<3>().normalized();
  // The centre's natural frame: X1 in the tangent plane, start_direction_deg above the horizontal.
  Vec3 horiz = Vec3::UnitZ().cross(nhat);
  if (horiz.norm() < 1e-6) horiz = Vec3::UnitX();
  horiz.normalize();
  const Vec3 up = nhat.cross(horiz).normalized();
  const double a0 = p.start_direction_deg * kPi / 180.0;
  Frame nat;
  nat.a = (std::cos(a0) * horiz + std::sin(a0) * up).normalized();
  nat.c = nhat;  // any normal completing the frame (parallel transported from here on)
  nat.b = nat.c.cross(nat.a);
  Vec3 x1 = horiz;  // principal direction estimate until Taubin has one
  Mat3 hess = Mat3::Zero();
  std::vector<Smoother> height(static_cast<std::size_t>(m));
  Smoother h33s, dgs;
  double last_grad = kf.state().tail<3>().norm();
  std::vector<Vec3> history = {rc, rc, rc};  // r_{c,k-2}, r_{c,k-1}, r_{c,k}
  double kappa_g = 0.0;

  SurfaceEpisode out;
  for (std::uint64_t k = 0; k < s.stop.max_steps; ++k) {
    // Formation about rc, turned `orientation` from the principal direction x1 about nhat.
    x1 = tangent_part(x1, nhat).normalized();
    const Vec3 x2e = nhat.cross(x1);
    const Vec3 e1 = std::cos(p.orientation) * x1 + std::sin(p.orientation) * x2e;
    const Vec3 e2 = nhat.cross(e1);
    const Vec3 prev_rc = history[1];
    if (k > 0) {
      pos = place(rc, e1, e2, nhat);
      for (int i = 0; i < n; ++i) pts.col(i) = pos[static_cast<std::size_t>(i)];
      y = readings_at(pos, k);
      geo = core::group_geometry<3>(pts);
      w = variances(y, k);
      const Vec3 dr = rc - prev_rc;
      kf.predict(core::transition_matrix<3>(dr), core::hessian_input<3>(hess, dr),
                 p.q * core::Model3::Cov::Identity());
      (void)kf.update(y, geo.c, geo.d, core::hessian_vec<3>(hess), w);  // eq. (42); on error the prediction stands
    }
    const double zc = kf.state()[0];
    const Vec3 grad = kf.state().tail<3>();
    const double gnorm = grad.norm();
    if (gnorm > 1e-9) {
      const Vec3 nn = grad / gnorm;
      nhat = nn;
    }
    // Alg. 7.2.1: surface points from the averaged heights of the in-plane agents.
    std::vector<Vec3> surf, plane;
    for (int i = 0; i < m; ++i) {
      plane.push_back(pos[static_cast<std::size_t>(i)]);
      const double h = height[static_cast<std::size_t>(i)].push((y[i] - zc) / std::max(gnorm, 1e-9), p.smoothing);
      surf.push_back(pos[static_cast<std::size_t>(i)] - h * nhat);
    }
    const auto te = taubin_estimate(rc, plane, surf, nhat);
    double kn = 0.0, k1n = 0.0;
    if (te) {
      nhat = te->normal;
      kn = te->kappa1;
      k1n = te->kappa2;
      if (te->directions_unique) x1 = te->t1;
    }
    x1 = tangent_part(x1, nhat).normalized();
    if (x1.dot(nat.a) < 0.0) x1 = -x1;
    const Vec3 x2 = nhat.cross(x1);
    // Alg. 7.2.3 with the planned next position.
    const Vec3 next = rc + p.speed * nat.a;
    if (k >= 2) {
      const auto ge = geodesic_curvature(history[0], history[1], rc, next, kn, x2);
      if (ge) kappa_g = ge->kappa_g_signed;
    }
    // eq. (151)-(154): the Hessian for the next filter step.
    const double h33 = h33s.push(h33_from_normal_agents(y[n - 3], y[n - 1], y[n - 2], pos[static_cast<std::size_t>(n - 3)],
                                                        pos[static_cast<std::size_t>(n - 1)], pos[static_cast<std::size_t>(n - 2)]),
                                 p.smoothing);
    const double dgrad = k > 0 ? dgs.push((gnorm - last_grad) / p.speed, p.smoothing) : 0.0;
    last_grad = gnorm;
    hess = hessian_from_curvatures(x1, x2, nhat, gnorm, kn, k1n, 0.0, dgrad, 0.0, h33);

    // Record.
    SurfaceStep st;
    st.k = k;
    st.centre = rc;
    st.agents = pos;
    st.true_value = field->value(rc);
    st.estimated_value = zc;
    const TaubinEstimate truth = true_principal(*field, rc);
    st.direction_error_deg = signed_angle_deg(truth.t1, tangent_part(x1, truth.normal), truth.normal);
    st.kappa1 = kn;
    st.kappa2 = k1n;
    st.true_kappa1 = truth.kappa1;
    st.true_kappa2 = truth.kappa2;
    st.kappa_g = kappa_g;
    out.centre_value.push_back(st.true_value);
    out.direction_error.push_back(st.direction_error_deg);
    out.steps.push_back(std::move(st));

    // eq. (130) and one step of eq. (121).
    SteeringInput in;
    in.curve = Frame{x1, x2, nhat};
    in.natural = nat;
    in.alpha = x1.dot(nat.a);
    in.kappa_n = kn;
    in.kappa_g = kappa_g;
    in.f = level_feedback(zc, p.level, p.level_gain);
    in.grad_norm = gnorm;
    in.mu = p.mu;
    const auto u = steering_control(in);
    history[0] = history[1];
    history[1] = rc;
    advance(rc, nat, u ? *u : SteeringControl{}, p.speed);
    history[2] = rc;
  }
  return out;
}

}  // namespace swarm::surface
