// Bearings-only tracking (thesis Sec. 6.4): bearings, EKF, optimal formation, merge condition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "swarm/core/quantile.hpp"
#include "swarm/core/random.hpp"
#include "swarm/tracking/tracking.hpp"

namespace swarm::tracking {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Tracking, BearingIsTheDirectionFromTheAgentToTheTargetInEveryQuadrant) {
  const Vec2 agent(1.0, 1.0);
  EXPECT_NEAR(bearing(Vec2(2.0, 1.0), agent), 0.0, 1e-15);
  EXPECT_NEAR(bearing(Vec2(1.0, 2.0), agent), kPi / 2, 1e-15);
  EXPECT_NEAR(bearing(Vec2(0.0, 0.0), agent), -3 * kPi / 4, 1e-15);  // arctan of the quotient would say pi/4
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-15);
}

TEST(Tracking, JacobianMatchesNumericalDerivativeOfTheBearings) {
  const std::vector<Vec2> agents = {Vec2(0, 0), Vec2(3, -1), Vec2(-2, 4)};
  Vec4 s;
  s << 1.5, 2.0, 0.3, -0.1;
  const MatX4 h = bearing_jacobian(s, agents);  // eq. (107)
  const double eps = 1e-6;
  for (int j = 0; j < 4; ++j) {
    Vec4 sp = s, sm = s;
    sp[j] += eps;
    sm[j] -= eps;
    const VecX num = (bearings(sp, agents) - bearings(sm, agents)) / (2 * eps);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(h(i, j), num[i], 1e-8) << "row " << i << " col " << j;
  }
}

TEST(Tracking, FisherInformationBlockOfEq115MatchesHtRinvH) {
  const Vec2 target(1.0, 2.0);
  const std::vector<Vec2> agents = {Vec2(0, 0), Vec2(4, 1), Vec2(-1, 5)};
  const double sw = 0.4;
  const Mat4 full = fisher_information(target, agents, sw);  // eq. (111)
  std::vector<double> theta, d;
  for (const auto& a : agents) {
    theta.push_back(bearing(target, a));
    d.push_back((target - a).norm());
  }
  const Mat2 block = fisher_position(theta, d, sw);  // eq. (115)
  EXPECT_LT((full.topLeftCorner<2, 2>() - block).norm(), 1e-12);
  EXPECT_LT(full.bottomRows<2>().norm() + full.rightCols<2>().norm(), 1e-15);  // velocity unobserved
}

// det I'(s) = (S^2 - c^2 - s^2) / 4 / sigma^4 with S = sum w, (s, c) the sums of eq. (116): a
// random search over the bearings never exceeds the value at our solution.
double fisher_det(const std::vector<double>& theta, const std::vector<double>& d) {
  return fisher_position(theta, d, 1.0).determinant();
}

TEST(Tracking, OptimalBearingsSatisfyEq116AndMaximiseTheFisherDeterminant) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 5;
    std::vector<double> d(static_cast<std::size_t>(n));
    for (auto& di : d) di = rng.uniform(1.0, 2.0);  // 1/d^2 within a factor 4: feasible for n >= 3
    if (n == 2) d[1] = d[0];                        // a pair only has a solution at equal ranges
    ASSERT_TRUE(optimal_formation_exists(d));
    const double heading = rng.uniform(-kPi, kPi);
    const auto th = optimal_bearings(d, heading, true);
    ASSERT_TRUE(th) << th.error().message;
    EXPECT_LT(optimality_residual(*th, d).norm(), 1e-9) << "n = " << n;  // eq. (116)
    // Every agent on the group's side: bearings within pi/2 of the heading.
    for (double t : *th) EXPECT_LT(std::abs(wrap_angle(t - heading)), kPi / 2 + 1e-12);
    // Numerical maximisation: random restarts + coordinate ascent never beat our determinant.
    const double ours = fisher_det(*th, d);
    double best = 0.0;
    for (int restart = 0; restart < 30; ++restart) {
      std::vector<double> t(static_cast<std::size_t>(n));
      for (auto& ti : t) ti = rng.uniform(-kPi, kPi);
      for (int sweep = 0; sweep < 40; ++sweep)
        for (auto& ti : t) {
          double bt = ti, bv = fisher_det(t, d);
          for (int g = 0; g < 72; ++g) {
            const double old = ti;
            ti = g * kPi / 36;
            if (fisher_det(t, d) > bv) {
              bv = fisher_det(t, d);
              bt = ti;
            }
            ti = old;
          }
          ti = bt;
        }
      best = std::max(best, fisher_det(t, d));
    }
    EXPECT_LE(best, ours * (1 + 1e-9));
    EXPECT_GT(best, ours * (1 - 1e-3)) << "the search should get close to the optimum";
  }
}

TEST(Tracking, PairFormationIsPerpendicularAndFourFormationIsFannedByQuarterPi) {
  const auto pair = perpendicular_pair(0.3);
  EXPECT_NEAR(std::abs(wrap_angle(pair[1] - pair[0])), kPi / 2, 1e-15);
  EXPECT_LT(optimality_residual(pair, {2.0, 2.0}).norm(), 1e-12);  // the perpendicular form solves eq. (116)
  const auto four = optimal_bearings({1, 1, 1, 1}, 0.0, true);
  ASSERT_TRUE(four);
  std::vector<double> t = *four;
  std::sort(t.begin(), t.end());
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], kPi / 4, 1e-9);
  EXPECT_NEAR(t.front() + t.back(), 0.0, 1e-9);  // centred on the heading
  // Without flipping: the classic 2 pi / N around the target for N = 3.
  const auto three = optimal_bearings({1, 1, 1}, 0.0, false);
  ASSERT_TRUE(three);
  std::vector<double> u = *three;
  std::sort(u.begin(), u.end());
  EXPECT_NEAR(u[1] - u[0], kPi / 3, 1e-9);  // 2 theta spaced 2 pi / 3 (equivalently theta spaced 2 pi / 3 mod pi)
}

TEST(Tracking, OptimalBearingsRefuseRangesWithoutASolution) {
  EXPECT_FALSE(optimal_formation_exists({1.0, 2.0}));
  const auto r = optimal_bearings({0.2, 1.0, 1.0}, 0.0);  // 1/0.04 = 25 > 1 + 1
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Infeasible);
  EXPECT_EQ(optimal_bearings({1.0}, 0.0).error().code, ErrorCode::InvalidArgument);
}

TEST(Tracking, FormationSlotsHaveTheCentreAsCentroidAndShrinkAsTheGroupClosesIn) {
  const Vec2 target(5, 5);
  for (int n : {2, 4}) {
    double last_size = 1e9;
    for (double dist : {4.0, 2.0, 1.0}) {
      const Vec2 centre = target - dist * Vec2(1, 0);
      const auto slots = formation_slots(target, centre, n);
      ASSERT_TRUE(slots);
      Vec2 c = Vec2::Zero();
      std::vector<double> theta, d;
      for (const auto& s : *slots) {
        c += s;
        theta.push_back(bearing(target, s));
        d.push_back((target - s).norm());
      }
      EXPECT_LT((c / n - centre).norm(), 1e-12);
      EXPECT_LT(optimality_residual(theta, d).norm(), 1e-9 * n);
      const double size = ((*slots).front() - (*slots).back()).norm();
      EXPECT_LT(size, last_size);
      last_size = size;
    }
  }
}

TEST(Tracking, GroupStepMovesAtSpeedVTowardsTheTargetAndNeverOvershoots) {
  const Vec2 rc(0, 0), rt(3, 4);
  const Vec2 next = group_step(rc, rt, 0.5);  // eq. (119)
  EXPECT_NEAR((next - rc).norm(), 0.5, 1e-15);
  EXPECT_NEAR((rt - next).norm(), 4.5, 1e-12);
  EXPECT_EQ(group_step(Vec2(2.9, 4), rt, 0.5), rt);
  const Mat2 m = 2.0 * Mat2::Identity();
  EXPECT_NEAR(tracking_cost(rc, rt, m), 25.0, 1e-12);  // eq. (117)
}

// A pursuit of a constant-velocity target at the target's speed with perfect knowledge: the
// group-target distance converges to a constant (the claim under Alg. 6.4.1).
TEST(Tracking, EqualSpeedPursuitDistanceConverges) {
  Vec2 rc(0, 0), rt(0, 5);
  const Vec2 vel(0.01, 0);
  std::vector<double> d;
  for (int k = 0; k < 20000; ++k) {
    rc = group_step(rc, rt, vel.norm());
    rt += vel;
    d.push_back((rc - rt).norm());
  }
  EXPECT_LT(std::abs(d[19999] - d[15000]), 1e-3);
  EXPECT_NEAR(d.back(), 2.5, 0.05);  // classic pursuit: half the initial distance for a perpendicular start
}

// --- EKF -----------------------------------------------------------------------------------

struct McStats {
  double mean_nees = 0.0;
  double final_error_median = 0.0;
};

// Monte Carlo of the EKF alone: a target with the model's own process noise, four agents in a
// ring around its path at range ~5, bearings with noise sigma_w.
McStats monte_carlo(int runs, int steps, double sigma_w, bool wrong_jacobian = false) {
  const double T = 0.1, sigma_v = 0.2;
  const Mat4 f = transition(T), q = process_noise(T, sigma_v);
  double nees_sum = 0.0;
  int nees_n = 0;
  std::vector<double> final_err;
  for (int r = 0; r < runs; ++r) {
    Rng rng(derive_seed(42, {static_cast<std::uint64_t>(r)}));
    Vec4 truth;
    truth << 0, 0, 0.1, 0.05;
    Mat4 p0 = Mat4::Zero();
    p0.diagonal() << 0.25, 0.25, 0.01, 0.01;
    Vec4 s0 = truth;
    for (int i = 0; i < 4; ++i) s0[i] += std::sqrt(p0(i, i)) * rng.normal();
    BearingEkf ekf(s0, p0);
    for (int k = 0; k < steps; ++k) {
      // v_k = G a_k, a_k ~ N(0, sigma_v^2 I): exactly the Q of process_noise().
      const double ax = sigma_v * rng.normal(), ay = sigma_v * rng.normal();
      Vec4 wv;
      wv << 0.5 * T * T * ax, 0.5 * T * T * ay, T * ax, T * ay;
      truth = f * truth + wv;
      std::vector<Vec2> agents;
      for (int i = 0; i < 4; ++i)
        agents.emplace_back(truth.head<2>() + 5.0 * Vec2(std::cos(i * kPi / 2 + 0.3), std::sin(i * kPi / 2 + 0.3)));
      VecX y = bearings(truth, agents);
      for (Eigen::Index i = 0; i < y.size(); ++i) y[i] += sigma_w * rng.normal();
      if (wrong_jacobian)  // a swapped sign in eq. (107) must show up as inconsistency
        for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = 2 * bearings(ekf.state(), agents)[i] - y[i];
      ekf.predict(f, q);
      EXPECT_TRUE(ekf.update(agents, y, sigma_w));
      if (k >= steps / 2) {
        nees_sum += ekf.nees(truth);
        ++nees_n;
      }
    }
    final_err.push_back((ekf.state().head<2>() - truth.head<2>()).norm());
  }
  return {nees_sum / nees_n, *core::median(final_err)};
}

TEST(Tracking, EkfIsNeesConsistentOverMonteCarlo) {
  const int runs = 100;
  const McStats st = monte_carlo(runs, 200, 0.05);
  // E[NEES] = 4 for a consistent filter; the average over runs x steps/2 correlated samples is
  // tight: accept [3, 5] (an inconsistent filter is off by a factor).
  EXPECT_GT(st.mean_nees, 3.0);
  EXPECT_LT(st.mean_nees, 5.0);
  const McStats bad = monte_carlo(30, 200, 0.05, true);
  EXPECT_GT(bad.mean_nees, 10.0) << "a filter fed inverted innovations must look inconsistent";
}

TEST(Tracking, EkfConvergesOnAConstantVelocityTargetWithThesisNoise) {
  // sigma_w = 0.4 (Sec. 6.4.5), four agents at range ~3: position error after settling.
  const McStats st = monte_carlo(40, 300, 0.4);
  EXPECT_LT(st.final_error_median, 0.5);
  EXPECT_LT(st.mean_nees, 8.0);  // the EKF's linearisation at large noise: mildly optimistic at worst
}

// --- Alg. 6.4.1 ------------------------------------------------------------------------------

TEST(Tracking, MergeHappensExactlyWhenTheAlgorithm641ConditionFails) {
  MergeCondition mc(MergeParams{3, 0.0, 1.0, false});
  // k:      0    1    2    3    4    5    6    7    8
  // V:     10    9    8    7    6    6.5  6.4  6.4  6.6
  // Memory full from k = 3. (1) bar V_k <= V_k holds when V_k is the max of its last 4 values:
  // k = 7 (6.4 >= max(6, 6.5, 6.4, 6.4)? no: 6.5 > 6.4) ... only k = 8 below (see expectations).
  const std::vector<double> v = {10, 9, 8, 7, 6, 6.5, 6.4, 6.4, 6.6, 6.7, 6.5};
  std::vector<int> merges, armed;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (mc.push(v[k])) merges.push_back(static_cast<int>(k));
    if (mc.armed()) armed.push_back(static_cast<int>(k));
  }
  // bar V at k = 8: max(6.5, 6.4, 6.4, 6.6) = 6.6 <= 6.6: armed at 8; V_9 - V_8 = 0.1 > 0: merge at 9.
  // k = 9: max(6.4, 6.4, 6.6, 6.7) = 6.7: armed; V_10 - V_9 < 0: no merge at 10.
  EXPECT_EQ(armed, (std::vector<int>{8, 9}));
  EXPECT_EQ(merges, (std::vector<int>{9}));
}

TEST(Tracking, MergeNeverHappensWhileTheCostKeepsFalling) {
  MergeCondition mc(MergeParams{5, 0.0, 1.0, false});
  for (int k = 0; k < 200; ++k) EXPECT_FALSE(mc.push(100.0 * std::exp(-0.01 * k) + 0.5 * std::sin(0.9 * k) * 0.0));
}

TEST(Tracking, MergeRespectsK1AndTheMemory) {
  // A flat cost that then rises by 5%: K1 = 0.1 tolerates it, K1 = 0.01 does not.
  const std::vector<double> v = {5, 5, 5, 5, 5.25};
  for (double k1 : {0.1, 0.01}) {
    MergeCondition mc(MergeParams{3, k1, 1.0, false});
    bool merged = false;
    for (double x : v) merged = mc.push(x) || merged;
    EXPECT_EQ(merged, k1 < 0.05) << "K1 = " << k1;
  }
  // Memory longer than the sequence: never checks (S4).
  MergeCondition longmem(MergeParams{10, 0.0, 1.0, false});
  for (double x : v) EXPECT_FALSE(longmem.push(x));
}

TEST(Tracking, MergeAsPrintedFlipsConditionOne) {
  // As printed (S5 inverted), a falling cost arms the check and a rise then merges.
  MergeCondition mc(MergeParams{2, 0.0, 1.0, true});
  const std::vector<double> v = {10, 9, 8, 8.5};
  std::vector<int> merges;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (mc.push(v[k])) merges.push_back(static_cast<int>(k));
  EXPECT_EQ(merges, (std::vector<int>{3}));
  MergeCondition ours(MergeParams{2, 0.0, 1.0, false});
  for (double x : v) EXPECT_FALSE(ours.push(x));
}

}  // namespace
}  // namespace swarm::tracking
