// Fig. 38 layout, the discretised Taubin estimate (Alg. 7.2.1, condition (138)), the geodesic
// curvature (Alg. 7.2.3) and the Hessian from curvatures (eq. (151)-(154)) of thesis Ch. VII.
#include <algorithm>
#include <cmath>
#include <string>

#include "swarm/field/field.hpp"
#include "swarm/surface/surface.hpp"

namespace swarm::surface {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Any unit vector perpendicular to n.
Vec3 perpendicular(const Vec3& n) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (a - a.dot(n) * n).normalized();
}

// Principal frame of the symmetric 2x2 matrix m in the tangent basis (b1, b2), Taubin's map.
void principal_from_matrix(const Mat2& m, const Vec3& b1, const Vec3& b2, const Vec3& n, TaubinEstimate& e) {
  const Eigen::SelfAdjointEigenSolver<Mat2> es(m);
  const double l_a = es.eigenvalues()[0], l_b = es.eigenvalues()[1];
  const Vec2 va = es.eigenvectors().col(0), vb = es.eigenvectors().col(1);
  const double k_a = 3.0 * l_a - l_b, k_b = 3.0 * l_b - l_a;  // Taubin [106]
  const bool a_first = std::abs(k_a) >= std::abs(k_b);
  const Vec2 v1 = a_first ? va : vb;
  e.kappa1 = a_first ? k_a : k_b;
  e.kappa2 = a_first ? k_b : k_a;
  e.t1 = (v1.x() * b1 + v1.y() * b2).normalized();
  e.t2 = n.cross(e.t1).normalized();
  e.normal = n;
}
}  // namespace

Expected<std::vector<Vec3>> fig38_layout(int n, double side, double normal_offset, bool symmetric) {
  if (n < 6)
    return make_error(ErrorCode::InvalidArgument,
                      "the Fig. 38 layout needs N >= 6 agents (Prop. 7.2.4: N - 3 >= 3 in-plane agents for condition "
                      "(138)); got N = " +
                          std::to_string(n));
  if (n == 7 && symmetric)
    return make_error(
        ErrorCode::Singular,
        "N = 7 in the symmetric Fig. 38 layout violates condition (138) for every surface (Prop. 7.2.4: "
        "the 4 in-plane directions are pairwise perpendicular); use N = 6, N >= 8 or a non-symmetric layout");
  if (!(side > 0.0) || !(normal_offset > 0.0))
    return make_error(ErrorCode::InvalidArgument, "side and normal_offset must be > 0");
  const int m = n - 3;
  const double spacing = 2.0 * kPi / m;
  const double radius = side / (2.0 * std::sin(kPi / m));
  std::vector<Vec3> out;
  for (int i = 0; i < m; ++i) {
    double psi = spacing * i;
    if (!symmetric && i > 0) psi += (i % 2 == 1 ? 0.12 : -0.07) * spacing;
    out.emplace_back(radius * std::cos(psi), radius * std::sin(psi), 0.0);
  }
  out.emplace_back(0.0, 0.0, -normal_offset);  // agent N-2 (index N-3)
  out.emplace_back(0.0, 0.0, normal_offset);   // agent N-1 (index N-2)
  out.emplace_back(0.0, 0.0, 0.0);             // agent N at the centre
  return out;
}

Expected<TaubinEstimate> taubin_estimate(const Vec3& rc, const std::vector<Vec3>& agents,
                                         const std::vector<Vec3>& points, const Vec3& n_prev, double tolerance) {
  const std::size_t m = points.size();
  if (m < 3) return make_error(ErrorCode::InvalidArgument, "Alg. 7.2.1 needs >= 3 surface points (N >= 6)");
  if (agents.size() != m) return make_error(ErrorCode::InvalidArgument, "one surface point per in-plane agent");
  std::vector<Vec3> d(m), q(m);
  for (std::size_t i = 0; i < m; ++i) {
    d[i] = points[i] - rc;
    q[i] = agents[i] - rc;
    if (d[i].norm() < 1e-12 || q[i].norm() < 1e-12)
      return make_error(ErrorCode::InvalidArgument, "an agent or surface point coincides with r_c");
  }
  // S.1: area-weighted face normals, n_fi = u_i x u_{i+1}, |f_i| = |q_i x q_{i+1}| / 2 (q = r_i - r_c).
  Vec3 nsum = Vec3::Zero();
  std::vector<double> area(m);
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3& a = q[i];
    const Vec3& b = q[(i + 1) % m];
    area[i] = 0.5 * a.cross(b).norm();
    nsum += area[i] * a.normalized().cross(b.normalized());
  }
  if (nsum.norm() < 1e-12) return make_error(ErrorCode::Singular, "degenerate faces: no normal estimate (S.1)");
  Vec3 n = nsum.normalized();
  if (n.dot(n_prev) < 0.0) n = -n;  // orient along the previous estimate
  TaubinEstimate e;
  // S.3 weights from the two faces adjacent to each point, normalised to sum 1.
  e.omega.resize(m);
  double wsum = 0.0;
  for (std::size_t i = 0; i < m; ++i) wsum += (e.omega[i] = 0.5 * (area[i] + area[(i + m - 1) % m]));
  if (wsum <= 0.0) return make_error(ErrorCode::Singular, "zero face areas (S.3 weights)");
  for (double& w : e.omega) w /= wsum;
  // S.2-S.3: projections T_i, directional curvatures kappa_i, M_v in a tangent basis.
  const Vec3 b1 = perpendicular(n);
  const Vec3 b2 = n.cross(b1);
  Mat2 mv = Mat2::Zero();
  e.kappa_i.resize(m);
  Vec3 t_first = Vec3::Zero();
  double c138 = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3 proj = d[i] - d[i].dot(n) * n;
    if (proj.norm() < 1e-12) return make_error(ErrorCode::Singular, "a surface point lies on the normal line (S.2)");
    const Vec3 t = proj.normalized();
    e.kappa_i[i] = 2.0 * n.dot(d[i]) / d[i].squaredNorm();
    const Vec2 tl(t.dot(b1), t.dot(b2));
    mv += e.omega[i] * e.kappa_i[i] * tl * tl.transpose();  // eq. (136)
    if (i == 0) t_first = t;
    const double theta = std::atan2(t_first.cross(t).dot(n), t_first.dot(t));
    c138 += e.omega[i] * e.kappa_i[i] * std::sin(2.0 * theta);  // eq. (138)
  }
  // S.4: diagonalise.
  principal_from_matrix(mv, b1, b2, n, e);
  e.condition138 = c138;
  double scale = 0.0;
  for (std::size_t i = 0; i < m; ++i) scale += std::abs(e.omega[i] * e.kappa_i[i]);
  e.directions_unique = std::abs(c138) > tolerance * std::max(scale, 1e-300);
  return e;
}

Status check_condition_138(const TaubinEstimate& e, double tolerance) {
  double scale = 0.0;
  for (std::size_t i = 0; i < e.kappa_i.size(); ++i) scale += std::abs(e.omega[i] * e.kappa_i[i]);
  if (std::abs(e.condition138) <= tolerance * std::max(scale, 1e-300))
    return make_error(
        ErrorCode::Singular,
        "condition (138) violated: sum omega_i kappa_i sin(2 theta_i) = " + std::to_string(e.condition138) +
            " (umbilic point, or T_1 along a principal direction): principal directions undefined");
  return ok_status();
}

Expected<Vec3> search_level(const field::Field& f, const Vec3& r, const Vec3& n, double level, double max_t) {
  double t = 0.0;
  for (int it = 0; it < 50; ++it) {
    const Vec3 p = r + t * n;
    const double g = f.value(p) - level;
    if (std::abs(g) < 1e-13 * std::max(1.0, std::abs(level))) return p;
    const double dg = f.gradient(p).dot(n);
    if (std::abs(dg) < 1e-300) break;
    t -= g / dg;
    if (std::abs(t) > max_t) break;
  }
  const Vec3 p = r + t * n;
  if (std::abs(t) <= max_t && std::abs(f.value(p) - level) < 1e-9 * std::max(1.0, std::abs(level))) return p;
  return make_error(ErrorCode::NotConverged, "no point of the level surface along n within max_t");
}

Mat3 numerical_hessian(const field::Field& f, const Vec3& r, double h) {
  Mat3 hs;
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = h * Vec3::Unit(k);
    hs.col(k) = (f.gradient(r + e) - f.gradient(r - e)) / (2.0 * h);
  }
  return 0.5 * (hs + hs.transpose());
}

double direction_error_deg(const TaubinEstimate& truth, const Vec3& x1) {
  const Vec3& n = truth.normal;
  const Vec3 to = tangent_part(x1, n);
  double a = std::atan2(truth.t1.cross(to).dot(n), truth.t1.dot(to));  // (-pi, pi]
  if (a > kPi / 2) a -= kPi;
  if (a <= -kPi / 2) a += kPi;
  return a * 180.0 / kPi;
}

TaubinEstimate true_principal(const field::Field& f, const Vec3& r) {
  const Vec3 g = f.gradient(r);
  const Vec3 n = g.normalized();
  const Mat3 h = numerical_hessian(f, r);
  const Vec3 b1 = perpendicular(n);
  const Vec3 b2 = n.cross(b1);
  // Second fundamental form kappa_n(t) = -t^T H t / |g| (eq. (151)); Taubin's M_p of a quadratic
  // form II has eigenvalues (3 k1 + k2)/8, (k1 + 3 k2)/8, but the frame is that of II itself.
  Mat2 ii;
  ii << b1.dot(h * b1), b1.dot(h * b2), b2.dot(h * b1), b2.dot(h * b2);
  ii *= -1.0 / g.norm();
  const Eigen::SelfAdjointEigenSolver<Mat2> es(ii);
  TaubinEstimate e;
  const double ka = es.eigenvalues()[0], kb = es.eigenvalues()[1];
  const bool a_first = std::abs(ka) >= std::abs(kb);
  const Vec2 v1 = es.eigenvectors().col(a_first ? 0 : 1);
  e.kappa1 = a_first ? ka : kb;
  e.kappa2 = a_first ? kb : ka;
  e.normal = n;
  e.t1 = (v1.x() * b1 + v1.y() * b2).normalized();
  e.t2 = n.cross(e.t1);
  e.directions_unique = std::abs(ka - kb) > 1e-9 * std::max(std::abs(ka), std::abs(kb));
  return e;
}

Expected<GeodesicEstimate> geodesic_curvature(const Vec3& rkm2, const Vec3& rkm1, const Vec3& rk, const Vec3& rkp1,
                                              double kappa_n, const Vec3& x2) {
  const Vec3 a = rkp1 - rkm1, b = rk - rkm2;
  const double step = (rk - rkm1).norm();
  if (a.norm() < 1e-12 || b.norm() < 1e-12 || step < 1e-12)
    return make_error(ErrorCode::InvalidArgument, "Alg. 7.2.3 needs distinct consecutive centre positions");
  const Vec3 tk = a.normalized(), tkm1 = b.normalized();  // S.1
  GeodesicEstimate g;
  g.kappa = std::acos(std::clamp(tk.dot(tkm1), -1.0, 1.0)) / step;  // S.2
  const double d = g.kappa * g.kappa - kappa_n * kappa_n;
  g.kappa_g = d > 0.0 ? std::sqrt(d) : 0.0;  // S.3
  g.kappa_g_signed = (tk - tkm1).dot(x2) < 0.0 ? -g.kappa_g : g.kappa_g;
  return g;
}

double h33_from_normal_agents(double z_nm2, double z_n, double z_nm1, const Vec3& r_nm2, const Vec3& r_n,
                              const Vec3& r_nm1, bool as_printed) {
  const double up = (z_nm1 - z_n) / (r_nm1 - r_n).norm();
  const double down = (z_n - z_nm2) / (r_n - r_nm2).norm();
  const double span = (r_nm1 - r_nm2).norm();
  return as_printed ? (up - down) / span : (up - down) / (0.5 * span);  // eq. (154)
}

Mat3 hessian_from_curvatures(const Vec3& x1, const Vec3& x2, const Vec3& n, double grad_norm, double kappa_n,
                             double kappa_1n, double tau_g, double dgrad_ds, double dgrad_ds1, double h33) {
  Mat3 hl;
  hl(0, 0) = -grad_norm * kappa_n;           // eq. (151)
  hl(0, 1) = hl(1, 0) = -grad_norm * tau_g;  // eq. (152)-(153), H12 = H21
  hl(0, 2) = hl(2, 0) = dgrad_ds;            // eq. (152)
  hl(1, 1) = -grad_norm * kappa_1n;          // eq. (153)
  hl(1, 2) = hl(2, 1) = dgrad_ds1;
  hl(2, 2) = h33;  // eq. (154)
  Mat3 r;
  r.col(0) = x1;
  r.col(1) = x2;
  r.col(2) = n;
  const Mat3 h = r * hl * r.transpose();
  return 0.5 * (h + h.transpose());
}

}  // namespace swarm::surface
