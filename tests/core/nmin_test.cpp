#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/erf.hpp"
#include "swarm/core/nmin.hpp"
#include "swarm/core/random.hpp"

using namespace swarm::core;

namespace {
// Sec. 6.3.3 prints sigma = 341.0085 (labelled sigma_2, it is the reading-noise estimate of eq.
// (46)) and N_min > 2.8429 for p = 0.9, eps = 50, m = 1.5; the field change of the step is not
// printed, so it is recovered from the printed bound: dz = eps + erf^-1(p) ((16/b + 4) s^4 / m^2)^(1/4).
constexpr double kSigma = 341.0085, kEps = 50.0, kM = 1.5, kBound = 2.8429;
double sec633_delta_z() {
  return kEps + erfinv(0.9) * std::pow((16.0 / kBound + 4.0) * std::pow(kSigma, 4) / (kM * kM), 0.25);
}
NminInput sec633(double p, NminVariant v) {
  NminInput in;
  in.sigma = kSigma;
  in.delta_z = sec633_delta_z();
  in.p = p;
  in.epsilon = kEps;
  in.m = kM;
  in.variant = v;
  return in;
}
}  // namespace

TEST(Nmin, ThesisVariantReproducesSection633) {
  const auto r90 = *compute_nmin(sec633(0.9, NminVariant::Thesis));
  EXPECT_NEAR(r90.bound, kBound, 1e-9);
  EXPECT_EQ(r90.n_min, 3);
  EXPECT_FALSE(r90.clamped);
  // The same step asked at p = 0.91: the thesis reports N_min = 4.
  const auto r91 = *compute_nmin(sec633(0.91, NminVariant::Thesis));
  EXPECT_EQ(r91.n_min, 4);
  EXPECT_GT(r91.bound, 3.0);
  EXPECT_LT(r91.bound, 4.0);
  // With a 5 cm step that field change corresponds to a gradient norm of about 1.24e4 per metre.
  EXPECT_NEAR(delta_z_estimate(0.05, sec633_delta_z() / 0.05), sec633_delta_z(), 1e-9);
}

TEST(Nmin, ExactVariantOnSection633NeedsOnlyTheObservableMinimum) {
  const auto r = *compute_nmin(sec633(0.9, NminVariant::Exact));
  EXPECT_LT(r.bound, 1.0);
  EXPECT_EQ(r.n_min, 3);
  EXPECT_TRUE(r.clamped);
  EXPECT_FALSE(r.clamp_reason.empty());
  EXPECT_NEAR(r.p1_numerical, r.p1_closed_form, 1e-9 * r.p1_closed_form);
}

TEST(Nmin, ExactVariantIsTheSmallestGroupWhoseFilteredVarianceMeetsEq5) {
  for (double sigma : {2.0, 5.0, 20.0}) {
    NminInput in;
    in.sigma = sigma;
    in.delta_z = 3.0;
    in.epsilon = 0.5;
    in.p = 0.95;
    in.m = 1.2;
    const auto r = *compute_nmin(in);
    const double t = std::pow((in.delta_z - in.epsilon) / (2.0 * erfinv(in.p)), 2);
    const double sv = sigma / in.m;
    EXPECT_LT(posterior_field_variance(r.n_unclamped, sv, sigma), t);
    if (r.n_unclamped > 1) {
      EXPECT_GE(posterior_field_variance(r.n_unclamped - 1, sv, sigma), t);
    }
    EXPECT_EQ(r.n_min, std::max(r.n_unclamped, 3));
    EXPECT_NEAR(r.p1_numerical, posterior_field_variance(r.n_min, sv, sigma), 1e-9 * r.p1_closed_form);
  }
}

TEST(Nmin, ClampsToTheThreeDimensionalMinimaAndSkipsSevenForCurvature) {
  NminInput in;
  in.sigma = 0.1;
  in.delta_z = 3.0;
  in.epsilon = 0.5;
  in.dims = 3;
  EXPECT_EQ(compute_nmin(in)->n_min, 4);
  in.require_curvature = true;
  EXPECT_EQ(compute_nmin(in)->n_min, 6);
  // Find inputs that want exactly 7 and check 8 is formed instead.
  for (double sigma = 1.0; sigma < 50.0; sigma *= 1.01) {
    in.sigma = sigma;
    const auto r = *compute_nmin(in);
    if (r.n_unclamped == 7) {
      EXPECT_EQ(r.n_min, 8);
      EXPECT_TRUE(r.clamped);
      return;
    }
  }
  ADD_FAILURE() << "no sigma gave N = 7";
}

// A step barely above epsilon needs a huge group: the answer comes at once, without the
// numerical check's N x N matrices (which once threw bad_alloc in an agent of a 24-agent swarm).
TEST(Nmin, AHugeGroupSizeIsAnsweredWithoutTheNumericalCheck) {
  NminInput in;
  in.sigma = 3.0;
  in.delta_z = 0.1001;
  in.epsilon = 0.1;
  const auto r = compute_nmin(in);
  ASSERT_TRUE(r.has_value());
  EXPECT_GT(r->n_min, kNminNumericalCheckMax);
  EXPECT_EQ(r->p1_numerical, -1.0);
  EXPECT_GT(r->p1_closed_form, 0.0);
}

TEST(Nmin, RejectsBadInputsAndReportsImpossibleSteps) {
  NminInput in;
  in.sigma = 1.0;
  in.delta_z = 3.0;
  in.epsilon = 0.5;
  in.p = 1.0;
  EXPECT_EQ(compute_nmin(in).error().code, swarm::ErrorCode::InvalidArgument);
  in.p = 0.9;
  in.sigma = -1.0;
  EXPECT_EQ(compute_nmin(in).error().code, swarm::ErrorCode::InvalidArgument);
  in.sigma = 1.0;
  in.delta_z = 0.4;  // below the resolution: no group helps
  EXPECT_EQ(compute_nmin(in).error().code, swarm::ErrorCode::Infeasible);
  in.variant = NminVariant::Thesis;  // as printed it still yields a number, flagged
  in.sigma = 0.001;
  auto r = compute_nmin(in);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->warning.empty());
  in.delta_z = 0.6;
  in.sigma = 10.0;  // the thesis's denominator goes negative
  EXPECT_EQ(compute_nmin(in).error().code, swarm::ErrorCode::Infeasible);
}

TEST(Nmin, FromPathEstimatesNoiseAndFieldChangeThenPicksTheNearestAgents) {
  // An agent walking through a linear field z = 10 x with unit noise: detrended sigma ~ 1.
  swarm::Rng rng(3);
  const int m = 40;
  swarm::VecX y(m);
  swarm::MatX path(2, m);
  for (int j = 0; j < m; ++j) {
    path.col(j) << 0.1 * j, 0.0;
    y(j) = 10.0 * 0.1 * j + rng.normal(0.0, 1.0);
  }
  NminInput params;
  params.p = 0.9;
  params.epsilon = 0.1;
  params.m = 1.5;
  const auto r = *nmin_from_path(y, path, 10.0, params);
  EXPECT_NEAR(r.delta_z, 1.0, 1e-12);
  EXPECT_NEAR(r.noise.variance, 1.0, 0.5);
  EXPECT_EQ(r.noise.estimator, NoiseEstimator::Detrended);
  EXPECT_GE(r.nmin.n_min, 3);
  swarm::MatX pos(2, 5);
  pos << 0.0, 5.0, 1.0, -2.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.1;
  EXPECT_EQ(nearest_group(pos, 0, 3), (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(nearest_group(pos, 0, 9).size(), 5u);
}
