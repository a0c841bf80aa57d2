// In-process 3D level-surface curve tracking episode (thesis Sec. 7.4); see episode.hpp.
#include "swarm/surface/episode.hpp"

#include <cmath>
#include <algorithm>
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
  Eigen::Matrix<double, 5, 5> info = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> rhs = Eigen::Matrix<double, 5, 1>::Zero();
  Vec3 ref1 = Vec3::Zero();
  std::vector<double> slot_angle(static_cast<std::size_t>(2 * m), 0.0), slot_radius(static_cast<std::size_t>(2 * m), 0.0);
  Smoother h33s, dgs, kgs;
  double last_grad = kf.state().tail<3>().norm();
  std::vector<Vec3> history = {rc, rc, rc};  // r_{c,k-2}, r_{c,k-1}, r_{c,k}
  double kappa_g = 0.0;

  SurfaceEpisode out;
  for (std::uint64_t k = 0; k < s.stop.max_steps; ++k) {
    // Formation about rc, turned `orientation` from the principal direction x1 about nhat.
    x1 = tangent_part(x1, nhat).normalized();
    const Vec3 x2e = nhat.cross(x1);
    // Sec. 7.4: agent 1 at pi/8 from the estimated principal direction, on alternate sides
    // (+pi/8 on even steps, -pi/8 on odd ones; see the slot fit below).
    const int parity = static_cast<int>(k % 2);
    const double orient = parity == 0 ? p.orientation : -p.orientation;
    const Vec3 e1 = std::cos(orient) * x1 + std::sin(orient) * x2e;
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
    // Alg. 7.2.1, the search along n: agent i's height below the level surface Gamma(r_c) of the
    // centre agent's reading is (y_i - y_N) / |grad z|. One reading is far too noisy for curvature
    // (5% of C = 20 is 0.11 in height against a curvature signal of 0.013), so the heights are
    // accumulated over steps, with forgetting (1 - smoothing), in a least-squares fit of
    //   s(phi) = rho (a cos phi + b sin phi) + rho^2 / 2 (c0 + c1 cos 2 phi + c2 sin 2 phi),
    // phi the agent's angle in a tangent basis transported along the path. The tilt (a, b) is
    // there because three in-plane agents at 120 degrees cannot tell a tilt of their plane (the
    // filter's gradient error) from the anisotropic curvature: on that lattice cos 2 theta_i =
    // cos theta_i, and since the Hessian input of the filter comes from these heights, the two
    // errors feed each other. Alternating the pi/8 offset between the two sides of the principal
    // direction (+pi/8 on even steps, -pi/8 on odd ones) samples 2 (N - 3) directions, on which
    // the model is identifiable. Alg. 7.2.1 then runs on the 2 (N - 3) tilt-free surface points
    // r'_j of the current and the previous step's agent directions.
    // Transport the reference tangent basis of the fit to the new tangent plane (minimal
    // rotation), so that data of different steps describe the same quadratic form while the
    // principal frame turns slowly against it (a vertical-anchored basis measured worse).
    ref1 = tangent_part(ref1, nhat);
    if (ref1.norm() < 1e-6) ref1 = tangent_part(x1, nhat);
    ref1.normalize();
    const Vec3 ref2 = nhat.cross(ref1);
    const double forget = 1.0 - p.smoothing;
    info *= forget;
    rhs *= forget;
    for (int i = 0; i < m; ++i) {
      const std::size_t j = static_cast<std::size_t>(parity * m + i);
      const Vec3 d = pos[static_cast<std::size_t>(i)] - rc;
      const double rho = d.norm();
      const double ph = std::atan2(d.dot(ref2), d.dot(ref1));  // angle in the transported basis
      slot_angle[j] = std::atan2(d.dot(e2), d.dot(e1)) + orient;  // body angle about x1
      slot_radius[j] = rho;
      Eigen::Matrix<double, 5, 1> row;
      row << rho * std::cos(ph), rho * std::sin(ph), 0.5 * rho * rho, 0.5 * rho * rho * std::cos(2 * ph),
          0.5 * rho * rho * std::sin(2 * ph);
      const double surface_height = -(y[i] - y[n - 1]) / std::max(gnorm, 1e-9);  // of Gamma(r_c) above agent i
      info += row * row.transpose();
      rhs += row * surface_height;
    }
    // The model's coefficients (a tiny ridge keeps the first steps, with too few directions, finite).
    const Eigen::Matrix<double, 5, 1> coef =
        (info + 1e-6 * Eigen::Matrix<double, 5, 5>::Identity()).ldlt().solve(rhs);
    auto model_height = [&](double body_angle, double rho) {  // tilt-free height at a body angle
      const Vec3 dir = std::cos(body_angle - orient) * e1 + std::sin(body_angle - orient) * e2;
      const double ph = std::atan2(dir.dot(ref2), dir.dot(ref1));
      return 0.5 * rho * rho * (coef[2] + coef[3] * std::cos(2 * ph) + coef[4] * std::sin(2 * ph));
    };
    const bool have_fit = k >= 1;
    std::vector<Vec3> surf, plane;
    for (int j = 0; j < (have_fit ? 2 * m : m); ++j) {
      const std::size_t js = static_cast<std::size_t>(have_fit ? j : parity * m + j);
      const double ph = slot_angle[js], rho = slot_radius[js];
      const Vec3 dir = std::cos(ph - orient) * e1 + std::sin(ph - orient) * e2;  // body angle ph about x1
      const Vec3 rj = rc + rho * dir;
      const double sj = model_height(ph, rho);
      plane.push_back(rj);
      surf.push_back(rj + sj * nhat);
    }
    // Alg. 7.2.1 wants the points counter-clockwise about n (S.1 faces).
    {
      std::vector<std::size_t> order(plane.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      auto ang = [&](std::size_t i) { const Vec3 d = plane[i] - rc; return std::atan2(d.dot(x2e), d.dot(x1)); };
      std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return ang(l) < ang(r); });
      std::vector<Vec3> p2, s2;
      for (auto i : order) { p2.push_back(plane[i]); s2.push_back(surf[i]); }
      plane.swap(p2);
      surf.swap(s2);
    }
    const auto te = taubin_estimate(rc, plane, surf, nhat);
    double kn = 0.0, k1n = 0.0;
    if (te) {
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
      if (ge) kappa_g = kgs.push(ge->kappa_g_signed, p.smoothing);  // running mean: one step's turn is mostly the mu term's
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
