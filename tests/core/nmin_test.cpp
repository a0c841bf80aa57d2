#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "swarm/core/erf.hpp"
#include "swarm/core/nmin.hpp"
#include "swarm/core/random.hpp"

using namespace swarm::core;

namespace {

// An independent check of eq. (47)/(102) and of the corrected form: no closed form of the thesis
// is used, only Def. 3.1.4 (a seeking step is coherent when Pr(Yhat(r) - Yhat(r0) > eps) >
// (1 + p) / 2) evaluated by Monte Carlo on simulated estimates.
constexpr double kEps = 0.5, kM = 1.5;

// N agents on a circle of radius 1 about the centre, simulated from the model of Ch. IV
// (A = I: the state [z, grad z] is a random walk with V = sigma_2^2 I; agent i reads
// z + (r_i - r_c) . grad z + w_i with W = sigma_3^2 I), filtered by a Kalman filter written
// here from its textbook recursion. Returns the filter's error of z, one per step after burn-in.
std::vector<double> simulated_kalman_errors(int n, double sigma3, int steps, std::uint64_t seed) {
  const double sigma2 = sigma3 / kM;  // Lemma 4.4.2's assumption
  swarm::Rng rng(seed);
  Eigen::MatrixXd c(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    c.row(i) << 1.0, std::cos(a), std::sin(a);
  }
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), xh = Eigen::Vector3d::Zero();
  Eigen::Matrix3d p = 100.0 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d v = sigma2 * sigma2 * Eigen::Matrix3d::Identity();
  const Eigen::MatrixXd w = sigma3 * sigma3 * Eigen::MatrixXd::Identity(n, n);
  std::vector<double> errors;
  const int burn_in = 200;
  for (int k = 0; k < burn_in + steps; ++k) {
    for (int j = 0; j < 3; ++j) x(j) += rng.normal(0.0, sigma2);
    Eigen::VectorXd y = c * x;
    for (int i = 0; i < n; ++i) y(i) += rng.normal(0.0, sigma3);
    p += v;  // predict (A = I)
    const Eigen::MatrixXd s = c * p * c.transpose() + w;
    const Eigen::MatrixXd gain = p * c.transpose() * s.inverse();
    xh += gain * (y - c * xh);
    p = (Eigen::Matrix3d::Identity() - gain * c) * p;
    if (k >= burn_in) errors.push_back(xh(0) - x(0));
  }
  return errors;
}

// Pr(dz + e_b - e_a > eps) over pairs of errors `gap` steps apart (far enough to be
// independent, as the proof of Prop. 4.4.3 treats the two estimates of a step).
double coherent_fraction(const std::vector<double>& e, double dz, int gap) {
  int hit = 0, n = 0;
  for (std::size_t a = 0; a + gap < e.size(); ++a, ++n) hit += dz + e[a + gap] - e[a] > kEps;
  return static_cast<double>(hit) / n;
}

double variance(const std::vector<double>& e) {
  double s = 0.0;
  for (double x : e) s += x * x;
  return s / static_cast<double>(e.size());
}

}  // namespace

TEST(Nmin, TheCorrectedFilteredVarianceMatchesASimulatedCooperativeKalmanFilter) {
  for (double sigma : {1.0, 4.0})
    for (int n : {3, 5, 8}) {  // fewer than 3 agents cannot observe [z, grad z] (the clamp)
      const auto e = simulated_kalman_errors(n, sigma, 40000, 17 + n);
      // 40000 autocorrelated errors: a few percent of sampling error.
      EXPECT_NEAR(variance(e), posterior_field_variance(n, sigma / kM, sigma),
                  0.06 * posterior_field_variance(n, sigma / kM, sigma))
          << "sigma " << sigma << ", N " << n;
    }
}

// The corrected N_min against a simulated cooperative Kalman filter, over a grid of sigma, dz, p
// and N = 3..12: (1) the Monte Carlo probability of a coherent step (Def. 3.1.4) with the
// simulated filter's errors agrees with the closed form 1/2 (1 + erf((dz - eps) / (2 sqrt(P1(N)))))
// (eq. (5) with the corrected eq. (43)), within 4 sampling standard deviations; (2) no N below
// N_min is coherent and N_min is, beyond that sampling error.
TEST(Nmin, ExactNminIsTheSmallestGroupWhoseSimulatedFilteredStepIsCoherent) {
  const int gap = 60, steps = 30000;
  int cases = 0, decisive = 0;
  for (double sigma : {1.0, 2.5}) {
    std::vector<std::vector<double>> errors(13);
    for (int n = 3; n <= 12; ++n) errors[n] = simulated_kalman_errors(n, sigma, steps, 1000 + n);
    for (double p : {0.8, 0.9})
      for (double q : {0.55, 0.65, 0.75, 0.85, 0.95, 1.05}) {
        const double dz = kEps + q * sigma;  // spans N_min from about 12 down to 3
        NminInput in;
        in.sigma = sigma;
        in.delta_z = dz;
        in.epsilon = kEps;
        in.m = kM;
        in.p = p;
        const auto r = compute_nmin(in);
        ASSERT_TRUE(r.has_value()) << r.error().message;
        const double thr = 0.5 * (1.0 + p);
        std::vector<double> mc(13, 0.0);
        for (int n = 3; n <= 12; ++n) {
          mc[n] = coherent_fraction(errors[n], dz, gap);
          const double closed =
              0.5 * (1.0 + std::erf((dz - kEps) / (2.0 * std::sqrt(posterior_field_variance(n, sigma / kM, sigma)))));
          // The filter's error is AR(1) with a coefficient 1 - K below 0.6 here: count a third of the pairs.
          const double sd = std::sqrt(closed * (1.0 - closed) / ((steps - gap) / 3.0)) + 1e-4;
          EXPECT_NEAR(mc[n], closed, 4 * sd + 0.003) << "sigma " << sigma << " dz " << dz << " N " << n;
        }
        const int n = r->n_unclamped;
        if (n < 3 || n > 12) continue;
        ++cases;
        const double sd = std::sqrt(thr * (1.0 - thr) / ((steps - gap) / 3.0));
        EXPECT_GT(mc[n], thr - 4 * sd) << "sigma " << sigma << " dz " << dz << " p " << p << ": N_min " << n
                                       << " is not coherent";
        for (int below = 3; below < n; ++below)
          EXPECT_LT(mc[below], thr + 4 * sd)
              << "sigma " << sigma << " dz " << dz << " p " << p << ": " << below << " < N_min already is";
        decisive += mc[n] > thr + 4 * sd && (n == 3 || mc[n - 1] < thr - 4 * sd);
      }
  }
  EXPECT_GE(cases, 16);
  std::printf("%d of %d grid points decide N_min by the Monte Carlo alone\n", decisive, cases);
}

// Eq. (47)/(102) as printed comes from Prop. 4.4.3's proof: sigma replaced by the printed
// P(1)^(1/2) = (1 / sqrt(2m)) (1 + 4/N)^(1/4) sigma_3 in eq. (5). Its N_min is the smallest N
// whose Monte Carlo step, with estimates of that standard deviation, is coherent.
TEST(Nmin, ThesisNminIsTheSmallestGroupCoherentUnderThePrintedFilteredVariance) {
  swarm::Rng rng(5);
  const int draws = 200000;
  int checked = 0;
  for (double sigma : {1.0, 2.0})
    for (double p : {0.9, 0.91})
      for (double q : {1.2, 1.45, 1.55, 1.65, 1.75, 1.85, 1.95, 2.2}) {
        const double dz = kEps + q * sigma;  // q = 1.2: infeasible; then N_min from about 30 down to 1
        NminInput in;
        in.sigma = sigma;
        in.delta_z = dz;
        in.epsilon = kEps;
        in.m = kM;
        in.p = p;
        in.variant = NminVariant::Thesis;
        const auto r = compute_nmin(in);
        const auto coherent = [&](int n) {
          const double sd = std::pow(1.0 + 4.0 / n, 0.25) * sigma / std::sqrt(2.0 * kM);
          int hit = 0;
          for (int i = 0; i < draws; ++i) hit += dz + rng.normal(0.0, sd) - rng.normal(0.0, sd) > kEps;
          return static_cast<double>(hit) / draws;
        };
        const double thr = 0.5 * (1.0 + p);
        if (!r) {
          // Infeasible: even a very large group is not coherent.
          EXPECT_EQ(r.error().code, swarm::ErrorCode::Infeasible);
          EXPECT_LT(coherent(100000), thr + 0.003) << "sigma " << sigma << " dz " << dz;
          continue;
        }
        const int n = r->n_unclamped;
        if (n > 40) continue;
        const double at_n = coherent(n), below = n > 1 ? coherent(n - 1) : 0.0;
        const double sd = std::sqrt(thr * (1.0 - thr) / draws);
        if (std::fabs(at_n - thr) < 4 * sd || std::fabs(below - thr) < 4 * sd) continue;
        ++checked;
        EXPECT_GT(at_n, thr) << "sigma " << sigma << " dz " << dz << " p " << p;
        EXPECT_LT(below, thr) << "sigma " << sigma << " dz " << dz << " p " << p;
      }
  EXPECT_GE(checked, 8);
}

// Sec. 6.3.3's printed figures are one agent's estimate at one step: sigma = 341.0085 and
// N_min > 2.8429 at p = 0.9 (eps = 50, m = 1.5); the step difference is not printed. Whatever
// it was, eq. (102) is decreasing in |dz|, and the same inputs at p = 0.91 must give a larger
// bound: the thesis's N_min = 4 at p = 0.91 is consistent with its N_min = 3 at p = 0.9 exactly
// when |dz| lies in the interval found here by bisection on compute_nmin (no inversion of the
// printed bound).
TEST(Nmin, TheThesisFiguresOfSection633AreConsistentForAnIntervalOfStepDifferences) {
  const auto n_at = [](double dz, double p) {
    NminInput in;
    in.sigma = 341.0085;
    in.delta_z = dz;
    in.epsilon = 50.0;
    in.m = 1.5;
    in.p = p;
    in.variant = NminVariant::Thesis;
    const auto r = compute_nmin(in);
    return r ? r->n_unclamped : 1000;
  };
  int both = 0;
  double lo = 1e9, hi = 0.0;
  for (double dz = 400.0; dz < 900.0; dz += 0.5)
    if (n_at(dz, 0.9) == 3 && n_at(dz, 0.91) == 4) {
      ++both;
      lo = std::min(lo, dz);
      hi = std::max(hi, dz);
    }
  ASSERT_GT(both, 0);
  // A narrow window: 2.8% of erf^-1(p) between the two p leaves about 2.7% of |dz| - eps.
  EXPECT_LT((hi - lo) / (lo - 50.0), 0.04) << lo << " .. " << hi;
  EXPECT_GT(hi, lo);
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

TEST(Nmin, DifferenceRmsIsTheRmsOfConsecutiveReadingDifferences) {
  swarm::VecX y(5);
  y << 1.0, 4.0, 0.0, 0.0, 3.0;  // differences 3, -4, 0, 3
  EXPECT_NEAR(difference_rms(y), std::sqrt((9.0 + 16.0 + 0.0 + 9.0) / 4.0), 1e-12);
  EXPECT_NEAR(difference_rms(y, 3), std::sqrt(4.5), 1e-12);  // the last 3 readings: 0, 0, 3
  EXPECT_EQ(difference_rms(y.head(1)), 0.0);
}
