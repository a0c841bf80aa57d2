#include <gtest/gtest.h>

#include "swarm/core/information_dynamics.hpp"
#include "swarm/core/random.hpp"

using namespace swarm::core;

namespace {
template <int Dim>
typename Model<Dim>::Points random_points(swarm::Rng& rng, int n) {
  typename Model<Dim>::Points r(Dim, n);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < Dim; ++a) r(a, i) = rng.uniform(-2.0, 2.0);
  return r;
}
template <int Dim>
typename Model<Dim>::Hessian random_hessian(swarm::Rng& rng) {
  typename Model<Dim>::Hessian h;
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b) h(a, b) = rng.uniform(-1.0, 1.0);
  return 0.5 * (h + h.transpose());
}

template <int Dim>
void check_quadratic_field_is_reproduced(std::uint64_t seed) {
  swarm::Rng rng(seed);
  for (int n = 1; n <= 12; ++n) {
    const auto r = random_points<Dim>(rng, n);
    const auto h = random_hessian<Dim>(rng);
    typename Model<Dim>::Point g, x0;
    for (int a = 0; a < Dim; ++a) {
      g(a) = rng.uniform(-1, 1);
      x0(a) = rng.uniform(-1, 1);
    }
    auto z = [&](const typename Model<Dim>::Point& x) {
      return 3.0 + g.dot(x - x0) + 0.5 * (x - x0).dot(h * (x - x0));
    };
    const auto geo = group_geometry<Dim>(r);
    typename Model<Dim>::State s;
    s(0) = z(geo.center);
    s.template tail<Dim>() = g + h * (geo.center - x0);
    const swarm::VecX y = predicted_readings<Dim>(geo.c, geo.d, s, hessian_vec<Dim>(h));
    for (int i = 0; i < n; ++i) EXPECT_NEAR(y(i), z(r.col(i)), 1e-12);  // eq. (7) is exact for a quadratic
  }
}
}  // namespace

TEST(InformationDynamics, MeasurementModelIsExactForAQuadraticFieldIn2D) { check_quadratic_field_is_reproduced<2>(1); }
TEST(InformationDynamics, MeasurementModelIsExactForAQuadraticFieldIn3D) { check_quadratic_field_is_reproduced<3>(2); }

TEST(InformationDynamics, CTransposeCIsBlockDiagonalWithCountAndSecondMoment) {
  swarm::Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 12;
    const auto r = random_points<3>(rng, n);
    const auto geo = group_geometry<3>(r);
    const swarm::MatX ctc = geo.c.transpose() * geo.c;
    const swarm::MatX d = r.colwise() - geo.center;
    EXPECT_NEAR(ctc(0, 0), n, 1e-12);
    EXPECT_LT(ctc.block(0, 1, 1, 3).norm(), 1e-12);  // sum of offsets from the centroid is zero
    EXPECT_LT((ctc.block(1, 1, 3, 3) - d * d.transpose()).norm(), 1e-12);
  }
}

TEST(InformationDynamics, StateEquationPropagatesTheGradientThroughTheHessianTerm) {
  // eq. (8)-(9): grad z(r_c,k) = grad z(r_c,k-1) + H dr exactly for a quadratic field; the
  // field value misses only the second-order term dr^T H dr / 2 (part of the model noise v).
  swarm::Rng rng(4);
  const auto h = random_hessian<2>(rng);
  Model2::Point g(0.3, -0.7), dr(0.2, 0.1);
  Model2::State s0;
  s0 << 1.5, g;
  const Model2::State s1 = transition_matrix<2>(dr) * s0 + hessian_input<2>(h, dr);
  EXPECT_NEAR(s1(0), 1.5 + g.dot(dr), 1e-15);
  EXPECT_LT((s1.tail<2>() - (g + h * dr)).norm(), 1e-15);
  EXPECT_EQ(transition_matrix<2>(dr).determinant(), 1.0);  // A_k is nonsingular
}
