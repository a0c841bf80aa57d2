#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/feasibility.hpp"
#include "swarm/core/formation.hpp"
#include "swarm/core/hinf.hpp"
#include "swarm/core/kalman.hpp"
#include "swarm/core/random.hpp"
#include "test_util.hpp"

using namespace swarm::core;
using swarm::MatX;
using swarm::VecX;

namespace {

// A group of N agents in a fixed polygon whose centre moves along a curve in a quadratic
// field; the truth follows eq. (9) exactly with Gaussian v and w (Assumption 4.4.1).
struct Scenario {
  int n = 4;
  int steps = 25;
  double radius = 0.4;
  double sv = 0.05;  // sigma_2 (model noise std)
  double sw = 0.3;   // sigma_3 (reading noise std)
  double p0 = 1.0;   // initial covariance scale
  Model2::Hessian h = (Model2::Hessian() << 0.4, 0.1, 0.1, 0.8).finished();
};

Model2::Point center_step(int k) { return Model2::Point(0.05 * std::cos(0.2 * k), 0.05 * std::sin(0.3 * k)); }

// Runs one seeded trajectory through `filter` (Kalman or H-inf, same API) and returns the
// estimation error of the posterior at `probe` and the filter's covariance then.
template <typename Filter>
std::pair<Model2::State, Model2::Cov> run_once(const Scenario& sc, Filter& f, swarm::Rng& rng, int probe) {
  const Model2::Points shape = regular_polygon(sc.n, sc.radius, 0.3);
  const Model2::Cov v = sc.sv * sc.sv * Model2::Cov::Identity();
  const VecX w = VecX::Constant(sc.n, sc.sw * sc.sw);
  const Model2::Cov p0 = sc.p0 * Model2::Cov::Identity();
  Model2::State truth;
  truth << 2.0, 0.5, -0.3;
  // The initial estimate is drawn from the prior N(truth, P0).
  f.reset(truth - swarm::test::gaussian<Model2::State>(rng, p0), p0);
  Model2::Point rc = Model2::Point::Zero();
  std::pair<Model2::State, Model2::Cov> out;
  for (int k = 0; k < sc.steps; ++k) {
    if (k > 0) {
      const Model2::Point dr = center_step(k);
      const Model2::Cov a = transition_matrix<2>(dr);
      const Model2::State hk = hessian_input<2>(sc.h, dr);
      truth = a * truth + hk + swarm::test::gaussian<Model2::State>(rng, v);
      f.predict(a, hk, v);
      rc += dr;
    }
    const Model2::Points r = shape.colwise() + rc;
    const auto geo = group_geometry<2>(r);
    VecX y = geo.c * truth + geo.d * hessian_vec<2>(sc.h);
    for (int i = 0; i < sc.n; ++i) y(i) += rng.normal(0.0, sc.sw);
    EXPECT_TRUE(f.update(y, geo.c, geo.d, hessian_vec<2>(sc.h), w).has_value());
    if (k == probe) out = {truth - f.state(), f.covariance()};
  }
  return out;
}

struct KalmanUnderTest : CooperativeKalman<2> {
  KalmanUnderTest() : CooperativeKalman<2>(Model2::State::Zero(), Model2::Cov::Identity()) {}
};
struct HinfUnderTest : CooperativeHinf<2> {
  explicit HinfUnderTest(double gamma)
      : CooperativeHinf<2>(Model2::State::Zero(), Model2::Cov::Identity(), gamma, Model2::Cov::Identity()) {}
};

}  // namespace

TEST(CooperativeKalman, UpdateEqualsTheTextbookGainAndJosephForm) {
  swarm::Rng rng(11);
  Model2::Points r(2, 5);
  for (int i = 0; i < 5; ++i) r.col(i) << rng.uniform(-1, 1), rng.uniform(-1, 1);
  const auto geo = group_geometry<2>(r);
  Model2::Cov p;
  p << 2.0, 0.3, -0.1, 0.3, 1.0, 0.2, -0.1, 0.2, 0.5;
  const Model2::State s(1.0, 0.2, -0.4);
  const VecX w = (VecX(5) << 0.1, 0.2, 0.3, 0.15, 0.25).finished();
  const VecX y = (VecX(5) << 1.1, 0.9, 1.3, 0.7, 1.0).finished();
  const Model2::HessianVec hv(0.1, 0.0, 0.0, 0.2);
  CooperativeKalman<2> kf(s, p);
  ASSERT_TRUE(kf.update(y, geo.c, geo.d, hv, w).has_value());
  const MatX wm = w.asDiagonal();
  const MatX k = p * geo.c.transpose() * (geo.c * p * geo.c.transpose() + wm).inverse();  // eq. (42) printed gain
  const MatX ikc = MatX::Identity(3, 3) - k * geo.c;
  const MatX joseph = ikc * p * ikc.transpose() + k * wm * k.transpose();
  EXPECT_LT((kf.gain() - k).norm(), 1e-12);
  EXPECT_LT((kf.covariance() - joseph).norm(), 1e-12);
  EXPECT_LT((kf.state() - (s + k * (y - geo.c * s - geo.d * hv))).norm(), 1e-12);
  // A full W gives the same answer as its diagonal.
  CooperativeKalman<2> kf2(s, p);
  ASSERT_TRUE(kf2.update_full(y, geo.c, geo.d, hv, wm).has_value());
  EXPECT_LT((kf2.covariance() - kf.covariance()).norm(), 1e-12);
}

TEST(CooperativeKalman, NeesStaysInItsChiSquareBandOver1000SeededRuns) {
  Scenario sc;
  const int runs = 1000;
  for (int probe : {2, 24}) {
    double sum = 0.0;
    for (int run = 0; run < runs; ++run) {
      swarm::Rng rng(swarm::derive_seed(2024, {static_cast<std::uint64_t>(run)}));
      KalmanUnderTest kf;
      auto [e, p] = run_once(sc, kf, rng, probe);
      sum += e.dot(p.llt().solve(e));
    }
    const auto [lo, hi] = swarm::test::nees_band(3, runs);
    EXPECT_GT(sum / runs, lo) << "probe " << probe;
    EXPECT_LT(sum / runs, hi) << "probe " << probe;
  }
}

TEST(CooperativeHinf, ActualErrorCovarianceMatchesMonteCarloAndFilterBoundIsConservative) {
  // The H-infinity P is not the error covariance; under Gaussian noise the actual error
  // covariance follows the Lyapunov recursion of the filter's own gains. Check (a) the Monte
  // Carlo NEES against that covariance is inside the chi-square band, (b) the filter's P bounds it.
  Scenario sc;
  const double gamma = 3.0;
  const int runs = 1000, probe = 24;
  // Lyapunov recursion with the (deterministic) gains of one run.
  {
    swarm::Rng rng(1);
    HinfUnderTest hf(gamma);
    const Model2::Points shape = regular_polygon(sc.n, sc.radius, 0.3);
    const Model2::Cov v = sc.sv * sc.sv * Model2::Cov::Identity();
    const MatX w = sc.sw * sc.sw * MatX::Identity(sc.n, sc.n);
    Model2::Cov sigma = sc.p0 * Model2::Cov::Identity();
    hf.reset(Model2::State::Zero(), sigma);
    Model2::Point rc = Model2::Point::Zero();
    Model2::Cov filter_p;
    for (int k = 0; k <= probe; ++k) {
      if (k > 0) {
        const Model2::Point dr = center_step(k);
        const Model2::Cov a = transition_matrix<2>(dr);
        hf.predict(a, Model2::State::Zero(), v);
        sigma = a * sigma * a.transpose() + v;
        rc += dr;
      }
      const auto geo = group_geometry<2>(shape.colwise() + rc);
      ASSERT_TRUE(hf.update(VecX::Zero(sc.n), geo.c, geo.d, Model2::HessianVec::Zero(), w.diagonal()).has_value());
      const MatX ikc = MatX::Identity(3, 3) - hf.gain() * geo.c;
      sigma = ikc * sigma * ikc.transpose() + hf.gain() * w * hf.gain().transpose();
      filter_p = hf.covariance();
    }
    // (b) S_k^-1 >= actual covariance.
    Eigen::SelfAdjointEigenSolver<MatX> es(filter_p - sigma);
    EXPECT_GT(es.eigenvalues().minCoeff(), -1e-12);
    double sum = 0.0;
    for (int run = 0; run < runs; ++run) {
      swarm::Rng r2(swarm::derive_seed(77, {static_cast<std::uint64_t>(run)}));
      HinfUnderTest f(gamma);
      auto [e, p] = run_once(sc, f, r2, probe);
      (void)p;
      sum += e.dot(sigma.llt().solve(e));
    }
    const auto [lo, hi] = swarm::test::nees_band(3, runs);
    EXPECT_GT(sum / runs, lo);
    EXPECT_LT(sum / runs, hi);
  }
}

TEST(CooperativeHinf, CostRatioStaysBelowGammaSquaredOnSeededDisturbances) {
  // eq. (11): J = sum |s_k - s^_k|^2_Q / (|s_0 - s^_0|^2_{P0^-1} + sum |w_k|^2_{W^-1} + |v_k|^2_{V^-1})
  // (the weights of the disturbance norms are the inverses, as in the filter (12)), with s^_k the
  // filter's one-step prediction. Run at 1.05x the exact feasibility threshold, where the bound is tight.
  const int n = 3;
  const double radius = 0.5, q = 1.0, vv = 0.01, ww = 0.04;
  const MatX c = observation_matrix_from_offsets(regular_polygon(n, radius));
  const double g_thr = *gamma_threshold(MatX::Identity(3, 3), c, q * MatX::Identity(3, 3), vv * MatX::Identity(3, 3),
                                        ww * MatX::Identity(n, n), 0.5 * vv * MatX::Identity(3, 3));
  for (double factor : {1.05, 2.0}) {
    const double gamma = factor * g_thr;
    double worst = 0.0;
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
      swarm::Rng rng(swarm::derive_seed(9, {seed}));
      const Model2::Cov p0 = 0.5 * vv * Model2::Cov::Identity();
      Model2::State truth(1.0, 0.5, -0.5);
      Model2::State est = truth;
      est(0) += rng.uniform(-0.1, 0.1);
      CooperativeHinf<2> hf(est, p0, gamma, q * Model2::Cov::Identity());
      double num = 0.0, den = (truth - est).dot(p0.llt().solve(truth - est));
      const auto geo = group_geometry<2>(regular_polygon(n, radius));
      for (int k = 0; k < 200; ++k) {
        const Model2::State e = truth - hf.state();
        num += q * e.squaredNorm();
        VecX wk(n);
        for (int i = 0; i < n; ++i) wk(i) = rng.uniform(-0.3, 0.3) * (k % 7 == 0 ? 3.0 : 1.0);
        den += wk.squaredNorm() / ww;
        ASSERT_TRUE(
            hf.update(geo.c * truth + wk, geo.c, geo.d, Model2::HessianVec::Zero(), VecX::Constant(n, ww)).has_value());
        Model2::State vk;
        for (int i = 0; i < 3; ++i) vk(i) = rng.uniform(-0.15, 0.15);
        den += vk.squaredNorm() / vv;
        truth += vk;
        hf.predict(Model2::Cov::Identity(), Model2::State::Zero(), vv * Model2::Cov::Identity());
      }
      worst = std::max(worst, num / den);
    }
    EXPECT_LT(worst, gamma * gamma) << "factor " << factor;
  }
}

TEST(CooperativeHinf, ReportsNotPositiveDefiniteInsteadOfNaNWhenGammaIsTooSmall) {
  const auto geo = group_geometry<2>(regular_polygon(3, 0.1));
  const Model2::State s0(1.0, 0.0, 0.0);
  CooperativeHinf<2> hf(s0, Model2::Cov::Identity(), 0.01, Model2::Cov::Identity());
  auto st = hf.update(VecX::Ones(3), geo.c, geo.d, Model2::HessianVec::Zero(), VecX::Constant(3, 0.1));
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().code, swarm::ErrorCode::NotPositiveDefinite);
  EXPECT_TRUE(hf.state().allFinite());
  EXPECT_EQ(hf.state(), s0);  // left unchanged
  EXPECT_EQ(hf.covariance(), Model2::Cov::Identity());
}

TEST(CooperativeHinf, ApproachesTheKalmanFilterAsGammaGrows) {
  const auto geo = group_geometry<2>(regular_polygon(5, 0.3));
  const Model2::State s0(1.0, 0.1, 0.2);
  const Model2::Cov p0 = 0.5 * Model2::Cov::Identity();
  CooperativeKalman<2> kf(s0, p0);
  CooperativeHinf<2> hf(s0, p0, 1e8, Model2::Cov::Identity());
  const VecX y = (VecX(5) << 1.0, 1.2, 0.8, 1.1, 0.9).finished();
  ASSERT_TRUE(kf.update(y, geo.c, geo.d, Model2::HessianVec::Zero(), VecX::Constant(5, 0.1)).has_value());
  ASSERT_TRUE(hf.update(y, geo.c, geo.d, Model2::HessianVec::Zero(), VecX::Constant(5, 0.1)).has_value());
  EXPECT_LT((kf.state() - hf.state()).norm(), 1e-9);
  EXPECT_LT((kf.covariance() - hf.covariance()).norm(), 1e-9);
}

TEST(CooperativeFilters, CovariancesStaySymmetricPositiveDefiniteOnRandom3DFormations) {
  swarm::Rng rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 4 + trial % 9;
    Model3::Points r(3, n);
    for (int i = 0; i < n; ++i) r.col(i) << rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1);
    CooperativeKalman<3> kf(Model3::State::Zero(), 10.0 * Model3::Cov::Identity());
    CooperativeHinf<3> hf(Model3::State::Zero(), 0.1 * Model3::Cov::Identity(), 50.0, Model3::Cov::Identity());
    for (int k = 0; k < 30; ++k) {
      Model3::Point dr(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1));
      r = r.colwise() + dr;
      const auto geo = group_geometry<3>(r);
      VecX y(n);
      for (int i = 0; i < n; ++i) y(i) = rng.normal();
      const Model3::Cov a = transition_matrix<3>(dr);
      kf.predict(a, Model3::State::Zero(), 1e-3 * Model3::Cov::Identity());
      hf.predict(a, Model3::State::Zero(), 1e-3 * Model3::Cov::Identity());
      ASSERT_TRUE(kf.update(y, geo.c, geo.d, Model3::HessianVec::Zero(), VecX::Constant(n, 0.5)).has_value());
      auto st = hf.update(y, geo.c, geo.d, Model3::HessianVec::Zero(), VecX::Constant(n, 0.5));
      EXPECT_TRUE(swarm::test::is_spd(kf.covariance()));
      EXPECT_TRUE(swarm::test::is_spd(hf.covariance()));
      EXPECT_TRUE(hf.state().allFinite());
      (void)st;
    }
  }
}

TEST(CooperativeFilters, RejectMismatchedSizes) {
  const auto geo = group_geometry<2>(regular_polygon(3, 0.3));
  CooperativeKalman<2> kf(Model2::State::Zero(), Model2::Cov::Identity());
  auto st = kf.update(VecX::Ones(4), geo.c, geo.d, Model2::HessianVec::Zero(), VecX::Ones(3));
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().code, swarm::ErrorCode::InvalidArgument);
}
