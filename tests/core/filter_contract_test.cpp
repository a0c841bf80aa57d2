// One contract, every cooperative filter: the Kalman filter (eq. (42)) and the H-infinity filter
// (eq. (12)-(15)), each in 2D and 3D, run through the same typed tests (as manif tests every Lie
// group with one suite). What each must hold whatever the formation and readings:
//   - the covariance is symmetric and positive definite after every predict and every update;
//   - a measurement only adds information: P(+) <= P(-) in the Loewner order (for H-infinity the
//     bound is the Kalman one plus the -Q/gamma^2 term, which a large gamma makes negligible);
//   - a reading with (almost) no information changes nothing (the state, and for H-infinity the
//     covariance moves only by its -Q/gamma^2 term, eq. (12));
//   - a refused update (wrong sizes, a non-finite reading, a W that is not positive definite)
//     returns a typed error and leaves the state and the covariance exactly as they were.
// Formations and readings are drawn from seeded generators: 30 random formations per filter.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "swarm/core/hinf.hpp"
#include "swarm/core/kalman.hpp"
#include "swarm/core/random.hpp"
#include "test_util.hpp"

namespace {

using namespace swarm::core;
using swarm::ErrorCode;
using swarm::MatX;
using swarm::VecX;

template <int D>
struct KalmanOf {
  static constexpr int kDim = D;
  using Filter = CooperativeKalman<D>;
  static Filter make(const typename Model<D>::Cov& p0) { return Filter(Model<D>::State::Zero(), p0); }
  // The posterior covariance of readings that carry no information: the prior.
  static typename Model<D>::Cov uninformed(const typename Model<D>::Cov& p0) { return p0; }
};
template <int D>
struct HinfOf {
  static constexpr int kDim = D;
  using Filter = CooperativeHinf<D>;
  // gamma large enough that the filter exists on every draw below (S_k stays positive definite).
  static Filter make(const typename Model<D>::Cov& p0) {
    return Filter(Model<D>::State::Zero(), p0, kGamma, Model<D>::Cov::Identity());
  }
  // eq. (12) without readings: S = P^-1 - Q/gamma^2 (with Q = I).
  static typename Model<D>::Cov uninformed(const typename Model<D>::Cov& p0) {
    using Cov = typename Model<D>::Cov;
    const Cov s = p0.ldlt().solve(Cov::Identity()) - Cov::Identity() / (kGamma * kGamma);
    return s.ldlt().solve(Cov::Identity());
  }
  static constexpr double kGamma = 200.0;
};

template <typename T>
class CooperativeFilterContract : public ::testing::Test {
 protected:
  static constexpr int D = T::kDim;
  using M = Model<D>;
  using Filter = typename T::Filter;

  struct Draw {
    GroupGeometry<D> geo;
    VecX y;
    VecX w;
    typename M::Cov a;
    typename M::State h;
    typename M::Cov v;
  };

  // A random formation of n agents (D + 2 to D + 9), a random motion and readings.
  static Draw draw(swarm::Rng& rng) {
    const int n = D + 2 + static_cast<int>(rng.uniform(0.0, 8.0));
    typename M::Points r(D, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < D; ++j) r(j, i) = rng.uniform(-1.0, 1.0);
    typename M::Point dr;
    for (int j = 0; j < D; ++j) dr(j) = rng.uniform(-0.2, 0.2);
    typename M::Hessian hess;
    for (int i = 0; i < D; ++i)
      for (int j = 0; j <= i; ++j) hess(i, j) = hess(j, i) = rng.uniform(-1.0, 1.0);
    Draw d{group_geometry<D>(r.colwise() + dr),
           VecX(n),
           VecX(n),
           transition_matrix<D>(dr),
           hessian_input<D>(hess, dr),
           rng.uniform(1e-4, 1e-2) * M::Cov::Identity()};
    for (int i = 0; i < n; ++i) {
      d.y(i) = rng.normal(0.0, 3.0);
      d.w(i) = rng.uniform(0.01, 1.0);
    }
    return d;
  }

  static typename M::Cov random_spd(swarm::Rng& rng) {
    typename M::Cov b;
    for (int i = 0; i < M::kState; ++i)
      for (int j = 0; j < M::kState; ++j) b(i, j) = rng.normal();
    return b * b.transpose() + 0.1 * M::Cov::Identity();
  }

  static bool exactly_symmetric(const typename M::Cov& p) { return (p - p.transpose()).cwiseAbs().maxCoeff() == 0.0; }

  // The smallest eigenvalue of a symmetric matrix.
  static double min_eigenvalue(const typename M::Cov& m) {
    return Eigen::SelfAdjointEigenSolver<typename M::Cov>(m).eigenvalues().minCoeff();
  }
};

using Filters = ::testing::Types<KalmanOf<2>, KalmanOf<3>, HinfOf<2>, HinfOf<3>>;
class FilterNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    return std::string(std::is_same_v<typename T::Filter, CooperativeKalman<T::kDim>> ? "Kalman" : "Hinf") +
           std::to_string(T::kDim) + "D";
  }
};
TYPED_TEST_SUITE(CooperativeFilterContract, Filters, FilterNames);

TYPED_TEST(CooperativeFilterContract, KeepsTheCovarianceSymmetricAndPositiveDefiniteAfterEveryStep) {
  swarm::Rng rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    auto f = TypeParam::make(this->random_spd(rng));
    for (int k = 0; k < 20; ++k) {
      const auto d = this->draw(rng);
      f.predict(d.a, d.h, d.v);
      ASSERT_TRUE(this->exactly_symmetric(f.covariance())) << "after predict, trial " << trial << " step " << k;
      ASSERT_TRUE(swarm::test::is_spd(f.covariance())) << "after predict, trial " << trial << " step " << k;
      const auto st = f.update(d.y, d.geo.c, d.geo.d, TestFixture::M::HessianVec::Zero(), d.w);
      ASSERT_TRUE(st.has_value()) << st.error().message;
      ASSERT_TRUE(this->exactly_symmetric(f.covariance())) << "after update, trial " << trial << " step " << k;
      ASSERT_TRUE(swarm::test::is_spd(f.covariance())) << "after update, trial " << trial << " step " << k;
      ASSERT_TRUE(f.state().allFinite());
    }
  }
}

TYPED_TEST(CooperativeFilterContract, AMeasurementNeverAddsUncertainty) {
  using M = typename TestFixture::M;
  swarm::Rng rng(12);
  for (int trial = 0; trial < 30; ++trial) {
    auto f = TypeParam::make(this->random_spd(rng));
    const auto d = this->draw(rng);
    const typename M::Cov prior = f.covariance();
    ASSERT_TRUE(f.update(d.y, d.geo.c, d.geo.d, M::HessianVec::Zero(), d.w).has_value());
    // P(-) - P(+) is positive semidefinite, up to rounding (and, for H-infinity, up to the
    // -Q/gamma^2 term: with gamma = 200 and Q = I it is 2.5e-5, scaled by the posterior).
    const double slack = 1e-9 * (1.0 + prior.norm()) + 1e-4 * f.covariance().norm();
    EXPECT_GE(this->min_eigenvalue(prior - f.covariance()), -slack) << "trial " << trial;
  }
}

TYPED_TEST(CooperativeFilterContract, AReadingWithoutInformationChangesNothing) {
  using M = typename TestFixture::M;
  swarm::Rng rng(13);
  for (int trial = 0; trial < 30; ++trial) {
    auto f = TypeParam::make(this->random_spd(rng));
    const auto d = this->draw(rng);
    const typename M::State s0 = f.state();
    const typename M::Cov expected = TypeParam::uninformed(f.covariance());
    // W = 1e12: the readings carry ~1e-12 of the prior's information.
    ASSERT_TRUE(f.update(d.y, d.geo.c, d.geo.d, M::HessianVec::Zero(), VecX::Constant(d.y.size(), 1e12)).has_value());
    EXPECT_LT((f.state() - s0).norm(), 1e-6 * (1.0 + d.y.norm())) << "trial " << trial;
    EXPECT_LT((f.covariance() - expected).norm(), 1e-6 * expected.norm()) << "trial " << trial;
  }
}

TYPED_TEST(CooperativeFilterContract, ARefusedUpdateReturnsATypedErrorAndChangesNothing) {
  using M = typename TestFixture::M;
  swarm::Rng rng(14);
  auto f = TypeParam::make(this->random_spd(rng));
  const auto d = this->draw(rng);
  f.predict(d.a, d.h, d.v);
  const typename M::State s0 = f.state();
  const typename M::Cov p0 = f.covariance();
  const Eigen::Index n = d.y.size();
  const auto unchanged = [&](const char* what) {
    EXPECT_EQ(f.state(), s0) << what;
    EXPECT_EQ(f.covariance(), p0) << what;
  };
  const auto hv = M::HessianVec::Zero();

  auto st = f.update(VecX::Ones(n + 1), d.geo.c, d.geo.d, hv, d.w);
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().code, ErrorCode::InvalidArgument);
  unchanged("one reading too many");

  VecX nan_y = d.y;
  nan_y(0) = std::numeric_limits<double>::quiet_NaN();
  st = f.update(nan_y, d.geo.c, d.geo.d, hv, d.w);
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().code, ErrorCode::InvalidArgument);
  unchanged("a NaN reading");

  VecX inf_y = d.y;
  inf_y(n - 1) = std::numeric_limits<double>::infinity();
  st = f.update(inf_y, d.geo.c, d.geo.d, hv, d.w);
  ASSERT_FALSE(st.has_value());
  unchanged("an infinite reading");

  VecX zero_w = d.w;
  zero_w(0) = 0.0;
  st = f.update(d.y, d.geo.c, d.geo.d, hv, zero_w);
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().code, ErrorCode::NotPositiveDefinite);
  unchanged("a zero reading variance");

  VecX nan_w = d.w;
  nan_w(0) = std::numeric_limits<double>::quiet_NaN();
  st = f.update(d.y, d.geo.c, d.geo.d, hv, nan_w);
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().code, ErrorCode::NotPositiveDefinite);
  unchanged("a NaN reading variance");

  MatX indefinite = MatX::Identity(n, n);
  indefinite(0, 0) = -1.0;
  st = f.update_full(d.y, d.geo.c, d.geo.d, hv, indefinite);
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().code, ErrorCode::NotPositiveDefinite);
  unchanged("an indefinite full W");

  st = f.update_full(d.y, d.geo.c, d.geo.d, hv, MatX::Identity(n, n + 1));
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().code, ErrorCode::InvalidArgument);
  unchanged("a W that is not square");

  // And the same filter still works afterwards.
  EXPECT_TRUE(f.update(d.y, d.geo.c, d.geo.d, hv, d.w).has_value());
}

TYPED_TEST(CooperativeFilterContract, AFullDiagonalWeightGivesTheSameUpdateAsTheVarianceVector) {
  using M = typename TestFixture::M;
  swarm::Rng rng(15);
  for (int trial = 0; trial < 30; ++trial) {
    const typename M::Cov p0 = this->random_spd(rng);
    auto a = TypeParam::make(p0);
    auto b = TypeParam::make(p0);
    const auto d = this->draw(rng);
    ASSERT_TRUE(a.update(d.y, d.geo.c, d.geo.d, M::HessianVec::Zero(), d.w).has_value());
    ASSERT_TRUE(b.update_full(d.y, d.geo.c, d.geo.d, M::HessianVec::Zero(), MatX(d.w.asDiagonal())).has_value());
    EXPECT_LT((a.state() - b.state()).norm(), 1e-9 * (1.0 + a.state().norm())) << "trial " << trial;
    EXPECT_LT((a.covariance() - b.covariance()).norm(), 1e-9 * (1.0 + a.covariance().norm())) << "trial " << trial;
  }
}

}  // namespace
