// 3D level surfaces (thesis Ch. VII): Fig. 38 layout, Taubin (Alg. 7.2.1), geodesic curvature
// (Alg. 7.2.3), Hessian from curvatures (eq. (151)-(154)), steering (eq. (130)).
#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/random.hpp"
#include "swarm/field/field.hpp"
#include "swarm/surface/surface.hpp"

namespace swarm::surface {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<field::Field> make(const std::string& kind, double radius, const Vec3& axes) {
  field::FieldSpec s = field::default_field_spec(*field::parse_field_kind(kind));
  s.center = Vec3::Zero();
  s.level = 20.0;
  s.radius = radius;
  s.semi_axes = axes;
  return field::make_field(s);
}

// The in-plane agents of a Fig. 38 layout at r (on the level surface), turned `offset` from the
// true principal direction t1, projected onto the surface along n (the search of Alg. 7.2.1),
// plus optional noise along n (std `sigma`, length units).
struct Samples {
  std::vector<Vec3> agents, points;
};
Samples surface_points(const field::Field& f, const Vec3& r, int n, double side, double offset, double sigma = 0.0,
                       std::uint64_t seed = 1) {
  const TaubinEstimate t = true_principal(f, r);
  const Vec3 e1 = std::cos(offset) * t.t1 + std::sin(offset) * t.t2;
  const Vec3 e2 = t.normal.cross(e1);
  const auto layout = fig38_layout(n, side, 0.3);
  EXPECT_TRUE(layout);
  Samples pts;
  Rng rng(seed);
  for (int i = 0; i < in_plane_count(n); ++i) {
    const Vec3 ri =
        r + (*layout)[static_cast<std::size_t>(i)].x() * e1 + (*layout)[static_cast<std::size_t>(i)].y() * e2;
    const auto p = search_level(f, ri, t.normal, f.value(r));
    EXPECT_TRUE(p);
    pts.agents.push_back(ri);
    pts.points.push_back(*p + sigma * rng.normal() * t.normal);
  }
  return pts;
}

double direction_error_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / kPi;
}

TEST(Surface, LayoutRefusesFewerThanSixAgentsAndSevenSymmetric) {
  for (int n : {3, 4, 5}) {
    const auto l = fig38_layout(n, 0.6, 0.3);
    ASSERT_FALSE(l);
    EXPECT_EQ(l.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(l.error().message.find("N >= 6"), std::string::npos) << l.error().message;
  }
  const auto seven = fig38_layout(7, 0.6, 0.3, true);
  ASSERT_FALSE(seven);
  EXPECT_EQ(seven.error().code, ErrorCode::Singular);
  EXPECT_NE(seven.error().message.find("(138)"), std::string::npos);
  EXPECT_TRUE(fig38_layout(7, 0.6, 0.3, false));
  for (int n : {6, 8, 9}) EXPECT_TRUE(fig38_layout(n, 0.6, 0.3));
}

TEST(Surface, LayoutIsFig38WithSideAndCentre) {
  const auto l = fig38_layout(6, 0.6, 0.3);
  ASSERT_TRUE(l);
  ASSERT_EQ(l->size(), 6u);
  EXPECT_NEAR(((*l)[0] - (*l)[1]).norm(), 0.6, 1e-12);  // Sec. 7.4: in-plane agents 0.6 apart
  EXPECT_NEAR(((*l)[1] - (*l)[2]).norm(), 0.6, 1e-12);
  EXPECT_NEAR((*l)[3].z(), -0.3, 1e-15);
  EXPECT_NEAR((*l)[4].z(), 0.3, 1e-15);
  EXPECT_LT((*l)[5].norm(), 1e-15);
  Vec3 c = Vec3::Zero();
  for (int i = 0; i < 3; ++i) c += (*l)[static_cast<std::size_t>(i)];
  EXPECT_LT(c.norm(), 1e-12);  // the centre agent at the in-plane agents' centre
}

// Exact samples: a sphere (umbilic: both curvatures, no unique direction), a cylinder and an
// ellipsoid (both curvatures and the direction of kappa1).
TEST(Surface, TaubinRecoversSphereCurvatureAndReportsUndefinedDirections) {
  const auto f = make("ellipsoid3d", 4.5, Vec3(4.5, 4.5, 4.5));
  const Vec3 r = Vec3(1.0, 2.0, 3.0).normalized() * 4.5;
  for (int n : {6, 8, 9}) {
    const Samples sp = surface_points(*f, r, n, 0.6, kPi / 8);
    const auto e = taubin_estimate(r, sp.agents, sp.points, r.normalized());
    ASSERT_TRUE(e) << e.error().message;
    EXPECT_NEAR(e->kappa1, -1.0 / 4.5, 2e-3) << "N = " << n;
    EXPECT_NEAR(e->kappa2, -1.0 / 4.5, 2e-3);
    EXPECT_NEAR(e->normal.dot(r.normalized()), 1.0, 1e-9);
    EXPECT_FALSE(e->directions_unique);  // condition (138) fails at an umbilic
    EXPECT_FALSE(check_condition_138(*e));
  }
}

TEST(Surface, TaubinRecoversCylinderAndEllipsoidCurvaturesAndDirections) {
  struct Case {
    std::string kind;
    Vec3 axes;
    Vec3 r;
  };
  const std::vector<Case> cases = {
      {"cylinder3d", Vec3::Zero(), Vec3(4.5, 0.0, 0.0)},
      {"cylinder3d", Vec3::Zero(), Vec3(4.5 * std::cos(1.0), 4.5 * std::sin(1.0), 2.0)},
      {"ellipsoid3d", Vec3(4.5, 3.5, 6.0), Vec3(4.5, 0.0, 0.0)},
      {"ellipsoid3d", Vec3(4.5, 3.0, 2.0), Vec3(0.0, 0.0, 2.0)},
  };
  for (const auto& c : cases) {
    const auto f = make(c.kind, 4.5, c.axes);
    Vec3 r = c.r;
    const TaubinEstimate truth = true_principal(*f, r);
    ASSERT_TRUE(truth.directions_unique);
    for (int n : {6, 8, 9}) {
      const Samples sp = surface_points(*f, r, n, 0.6, kPi / 8);
      const auto e = taubin_estimate(r, sp.agents, sp.points, truth.normal);
      ASSERT_TRUE(e) << e.error().message;
      const double tol = 0.03 * std::abs(truth.kappa1) + 1e-3;
      EXPECT_NEAR(e->kappa1, truth.kappa1, tol) << c.kind << " N = " << n;
      EXPECT_NEAR(e->kappa2, truth.kappa2, tol) << c.kind << " N = " << n;
      EXPECT_LT(direction_error_deg(e->t1, truth.t1), 3.0) << c.kind << " N = " << n;
      EXPECT_TRUE(e->directions_unique);
      EXPECT_TRUE(check_condition_138(*e));
    }
  }
  // Sign convention (151): a cylinder's circle has kappa_n = -1/R, its axis 0.
  const auto cyl = make("cylinder3d", 4.5, Vec3::Zero());
  const TaubinEstimate t = true_principal(*cyl, Vec3(4.5, 0, 0));
  EXPECT_NEAR(t.kappa1, -1.0 / 4.5, 1e-6);
  EXPECT_NEAR(t.kappa2, 0.0, 1e-6);
  EXPECT_LT(direction_error_deg(t.t1, Vec3::UnitY()), 1e-4);
}

TEST(Surface, TaubinDegradesGracefullyWithNoise) {
  const auto f = make("cylinder3d", 4.5, Vec3::Zero());
  const Vec3 r(4.5, 0, 0);
  const TaubinEstimate truth = true_principal(*f, r);
  double last = -1.0;
  for (double sigma : {1e-4, 1e-3, 3e-3}) {
    double err = 0.0, derr = 0.0;
    const int trials = 200;
    for (int s = 0; s < trials; ++s) {
      const Samples sp = surface_points(*f, r, 6, 0.6, kPi / 8, sigma, static_cast<std::uint64_t>(s + 1));
      const auto e = taubin_estimate(r, sp.agents, sp.points, truth.normal);
      ASSERT_TRUE(e);
      err += std::abs(e->kappa1 - truth.kappa1);
      derr += direction_error_deg(e->t1, truth.t1);
    }
    err /= trials;
    derr /= trials;
    // kappa_i = 2 n.(r' - r_c) / |r' - r_c|^2: noise sigma along n gives ~2 sigma / rho^2 per kappa_i.
    const double rho2 = 0.12;
    EXPECT_LT(err, 3.0 * 2.0 * sigma / rho2 + 2e-3) << "sigma = " << sigma;
    EXPECT_GT(err, last);  // monotone in the noise
    last = err;
    if (sigma <= 1e-3) {
      EXPECT_LT(derr, 15.0) << "sigma = " << sigma;
    }
  }
}

TEST(Surface, TaubinWithFourPerpendicularDirectionsViolatesCondition138) {
  // Seven agents symmetric = 4 in-plane directions pairwise perpendicular: M_v is diagonal in the
  // T_1 basis whatever the surface, so T_1 would be returned as a principal direction.
  const auto f = make("cylinder3d", 4.5, Vec3::Zero());
  const Vec3 r(4.5, 0, 0);
  const TaubinEstimate truth = true_principal(*f, r);
  const double rho = 0.4;
  std::vector<Vec3> agents, pts;
  for (int i = 0; i < 4; ++i) {
    const double a = kPi / 8 + i * kPi / 2;
    const Vec3 ri = r + rho * (std::cos(a) * truth.t1 + std::sin(a) * truth.t2);
    agents.push_back(ri);
    pts.push_back(*search_level(*f, ri, truth.normal, 20.0));
  }
  const auto e = taubin_estimate(r, agents, pts, truth.normal);
  ASSERT_TRUE(e);
  EXPECT_FALSE(e->directions_unique);
  EXPECT_NEAR(e->condition138, 0.0, 1e-12);
  const auto st = check_condition_138(*e);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Singular);
}

TEST(Surface, GeodesicCurvatureOfACircleOnACylinderIsZeroAndOfATiltedCircleIsNot) {
  // A horizontal circle of radius R on the cylinder: kappa = 1/R = |kappa_n|, kappa_g = 0.
  const double R = 4.5, ds = 0.05;
  auto pt = [&](int k, double tilt) {
    const double a = k * ds / R;
    return Vec3(R * std::cos(a), R * std::sin(a), tilt * k * ds);
  };
  const Vec3 x2 = Vec3::UnitZ();  // n x x1 at (R, 0, 0) with x1 = +y: (1,0,0) x (0,1,0) = z
  const auto g = geodesic_curvature(pt(-2, 0), pt(-1, 0), pt(0, 0), pt(1, 0), -1.0 / R, x2);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->kappa, 1.0 / R, 1e-3);
  EXPECT_LT(g->kappa_g, 0.03);
  // A circle in a plane through the centre of a sphere of radius R (a geodesic) vs a small
  // circle of radius r < R on it: kappa_g = sqrt(1/r^2 - 1/R^2).
  const double r = 2.0;
  const double h = std::sqrt(R * R - r * r);
  auto small = [&](int k) {
    const double a = k * ds / r;
    return Vec3(r * std::cos(a), r * std::sin(a), h);
  };
  const auto gs = geodesic_curvature(small(-2), small(-1), small(0), small(1), -1.0 / R, Vec3::UnitZ());
  ASSERT_TRUE(gs);
  EXPECT_NEAR(gs->kappa_g, std::sqrt(1 / (r * r) - 1 / (R * R)), 5e-3);
  EXPECT_FALSE(geodesic_curvature(pt(0, 0), pt(0, 0), pt(0, 0), pt(1, 0), 0.0, x2));
}

TEST(Surface, HessianFromCurvaturesMatchesTheFieldsHessianOnALineOfCurvature) {
  for (const std::string kind : {"cylinder3d", "ellipsoid3d"}) {
    const auto f = make(kind, 4.5, Vec3(4.5, 3.5, 6.0));
    const Vec3 r(4.5, 0.0, 0.0);
    const TaubinEstimate t = true_principal(*f, r);
    const Mat3 h = numerical_hessian(*f, r);
    const double g = f->gradient(r).norm();
    // H13 = d|g|/ds along x1 and H23 along x2 by central differences; H33 from three readings
    // along n at spacing 0.3 (eq. (154) corrected; as printed gives half).
    const double e = 1e-4;
    const double dg1 = (f->gradient(r + e * t.t1).norm() - f->gradient(r - e * t.t1).norm()) / (2 * e);
    const double dg2 = (f->gradient(r + e * t.t2).norm() - f->gradient(r - e * t.t2).norm()) / (2 * e);
    const Vec3 rm = r - 0.3 * t.normal, rp = r + 0.3 * t.normal;
    const double h33 = h33_from_normal_agents(f->value(rm), f->value(r), f->value(rp), rm, r, rp);
    const double h33p = h33_from_normal_agents(f->value(rm), f->value(r), f->value(rp), rm, r, rp, true);
    EXPECT_NEAR(h33, t.normal.dot(h * t.normal), 1e-6) << kind;  // exact for a quadratic field
    EXPECT_NEAR(h33p, 0.5 * h33, 1e-9);
    const Mat3 est = hessian_from_curvatures(t.t1, t.t2, t.normal, g, t.kappa1, t.kappa2, 0.0, dg1, dg2, h33);
    EXPECT_LT((est - h).norm(), 1e-5 * h.norm()) << kind << "\n" << est << "\nvs\n" << h;
    EXPECT_LT((est - est.transpose()).norm(), 1e-15);
  }
}

TEST(Surface, SteeringLawAlignsTheHeadingAndDecreasesTheLyapunovFunction) {
  // Lyapunov V = -ln(x1.X1) + h(z) with a fixed straight curve in a linear field z = n . r: V(131)
  // decreases at the rate -mu (1 - c^2)/c.
  const Vec3 n = Vec3::UnitZ();
  const Vec3 x1 = Vec3::UnitX();
  const Vec3 x2 = n.cross(x1);
  Frame nat;
  nat.a = Vec3(1.0, 0.6, 0.5).normalized();
  nat.b = n.cross(nat.a).normalized();
  nat.c = nat.a.cross(nat.b);
  Vec3 r(0, 0, -0.5);
  const double C = 0.0, gain = 0.5, mu = 1.0, ds = 0.01;
  auto lyap = [&](const Vec3& p, const Frame& fr) {
    return -std::log(x1.dot(fr.a)) + 0.5 * gain * (p.z() - C) * (p.z() - C);
  };
  double v = lyap(r, nat);
  for (int k = 0; k < 3000; ++k) {
    SteeringInput in;
    in.curve = Frame{x1, x2, n};
    in.natural = nat;
    in.alpha = x1.dot(nat.a);
    in.f = level_feedback(r.z(), C, gain);
    in.grad_norm = 1.0;
    in.mu = mu;
    const auto u = steering_control(in);
    ASSERT_TRUE(u);
    advance(r, nat, *u, ds);
    const double vn = lyap(r, nat);
    EXPECT_LE(vn, v + 1e-6) << "step " << k;
    v = vn;
  }
  EXPECT_NEAR(nat.a.dot(x1), 1.0, 1e-3);
  EXPECT_NEAR(r.z(), C, 2e-2);
  EXPECT_NEAR(nat.a.cross(nat.b).dot(nat.c), 1.0, 1e-12);  // frame stays right-handed orthonormal
  // Outside the domain of (128): refused.
  SteeringInput bad;
  bad.curve = Frame{x1, x2, n};
  bad.natural = Frame{-x1, -x2, n};
  EXPECT_FALSE(steering_control(bad));
}

}  // namespace
}  // namespace swarm::surface
