#pragma once
// Steady state and feasibility of the cooperative filters (thesis Sec. 4.2.2 and 4.4.1).
//
// These are analysis tools on dynamic-size matrices (state dimension n + 1, any N).
// Scalar weights follow the thesis: Q = q I (q = sigma_1^2), V = v I (v = sigma_2^2, model
// noise), W = w I (w = sigma_3^2, reading noise); all three are VARIANCES.
//
// Errata handled here (see MISSION.md, "Known errata"):
//  * eq. (31)-(32): the second moment of a symmetric formation is a^2 N / 2, not a N / 2;
//  * eq. (43): C^T W^-1 C = (1/sigma_3^2) diag(N, a^2 N/2, a^2 N/2) and the posterior variance of
//    z is -s2^2/2 + (s2/2) sqrt(s2^2 + 4 s3^2 / N) (the print has s3^2 under the root);
//  * eq. (23): the print's max(0, ...) hides denominators <= 0, where diagonal dominance (and so
//    this sufficient bound) cannot hold for any gamma: that is reported as Infeasible;
//  * eq. (18) S_0 = P_0^-1 is not used: S_k of eq. (17) is applied from k = 0, as in the filter.
#include "swarm/core/expected.hpp"
#include "swarm/core/types.hpp"

namespace swarm::core {

struct RiccatiOptions {
  int max_iterations = 200000;
  double rel_tol = 1e-15;  // stop when ||P_{k+1} - P_k||_F <= rel_tol ||P_k||_F
};

struct SteadyState {
  MatX prior;          // P(-), the one-step prediction covariance (P_k of eq. (15))
  MatX posterior;      // P(+) = (P(-)^-1 + C^T W^-1 C)^-1 (Kalman) or S^-1 (H-infinity)
  int iterations = 0;  // 0 for closed forms
};

// Numerical steady state of the Kalman recursion eq. (42): iterate
// P(-) <- A (P(-)^-1 + C^T W^-1 C)^-1 A^T + V from P(-) = V until it converges.
// NotConverged if it does not settle within the budget (e.g. an unobservable formation).
Expected<SteadyState> kalman_steady_state(const MatX& a, const MatX& c, const MatX& v, const MatX& w,
                                          const RiccatiOptions& opt = {});

// Closed form for A = I, V = v I, W = w I and any formation with C^T C > 0 (eq. (43) generalised;
// as in Prop. 4.2.2 the quadratic P^2 - v P - v X = 0 has commuting coefficients):
// P(-) = (v I + (v^2 I + 4 v X)^(1/2)) / 2 with X = w (C^T C)^-1, and P(+) = P(-) - v I.
Expected<SteadyState> kalman_steady_state_closed_form(const MatX& c, double v, double w);

// eq. (43), corrected, for N agents evenly spaced on a circle of radius a (2D): diagonals of
// P(+) and P(-). dims = 3 assumes an isotropic formation, second moment a^2 N / 3 per axis.
// sigma_v = sigma_2, sigma_w = sigma_3 are standard deviations here, as in eq. (43).
struct DiagonalSteadyState {
  VecX prior;
  VecX posterior;
};
Expected<DiagonalSteadyState> kalman_steady_state_symmetric(int n_agents, double radius, double sigma_v, double sigma_w,
                                                            int dims = 2);
// eq. (43) exactly as printed in the thesis (s3^2 under the first root), for comparison only.
VecX kalman_posterior_as_printed(int n_agents, double radius, double sigma_v, double sigma_w);

// Result of running the H-infinity Riccati recursion (16)-(19) at one gamma.
struct HinfRecursion {
  bool feasible = false;   // S_k > 0 at every step and P_k converged
  bool converged = false;  // P_k settled within the budget
  int iterations = 0;
  int failed_at = -1;  // the step k at which S_k stopped being positive definite, or -1
  MatX p;              // last P_k (the steady state P^s when converged)
  MatX s_inv;          // last S_k^-1
};
HinfRecursion hinf_riccati(const MatX& a, const MatX& c, const MatX& q, const MatX& v, const MatX& w, double gamma,
                           const MatX& p0, const RiccatiOptions& opt = {});

// Prop. 4.2.2 closed form with A = I and scalar weights: P^s = (v I + (v^2 I + 4 v X)^(1/2)) / 2,
// X = (C^T C / w - q / gamma^2 I)^-1. Infeasible if X is not positive definite.
Expected<MatX> hinf_steady_state_closed_form(const MatX& c, double q, double v, double w, double gamma);
// eq. (32), corrected (a^2 N / 2), for N agents on a circle of radius a: the diagonal of P^s.
Expected<VecX> hinf_steady_state_symmetric(int n_agents, double radius, double q, double v, double w, double gamma);

// eq. (23): the sufficient bound on gamma (returned as gamma, not gamma^2) for an arbitrary
// formation from diagonal dominance of X^-1 (eq. (26)-(30)); offsets d_i = r_i - r_c are the
// columns of `offsets` (2 or 3 rows; in 3D each row j needs |sum d_j| + sum_{l != j} |sum d_j d_l|).
Expected<double> gamma_bound_arbitrary(const MatX& offsets, double q, double w);
// eq. (31), corrected: gamma^2 > max(q w / N, 2 q w / (a^2 N)) for the symmetric formation.
Expected<double> gamma_bound_symmetric(int n_agents, double radius, double q, double w);
// The exact condition for X > 0: gamma^2 > q w / lambda_min(C^T C). With A = I this is also the
// exact infinite-horizon feasibility threshold (checked numerically by gamma_threshold()).
Expected<double> gamma_bound_eigen(const MatX& c, double q, double w);

// The exact feasibility threshold on gamma for a formation and weights: the smallest gamma at
// which the recursion (16)-(19) from p0 keeps S_k > 0 and converges, by bisection to rel_tol.
// Near the threshold the recursion converges slowly, so "converges within opt.max_iterations"
// makes the answer an upper estimate of the infimum (tight to about 1e-6 with the defaults).
struct GammaThresholdOptions {
  RiccatiOptions riccati{20000, 1e-13};
  double rel_tol = 1e-9;
};
Expected<double> gamma_threshold(const MatX& a, const MatX& c, const MatX& q, const MatX& v, const MatX& w,
                                 const MatX& p0, const GammaThresholdOptions& opt = {});

// The observation matrix C (eq. (22)) of a formation given by its offsets from the centre.
MatX observation_matrix_from_offsets(const MatX& offsets);

}  // namespace swarm::core
