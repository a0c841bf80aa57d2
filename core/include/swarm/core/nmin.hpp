#pragma once
// Minimum group size N_min that makes a group's seeking steps coherent (thesis Sec. 4.4.2,
// Prop. 4.4.3, eq. (44)-(47), Alg. 4.4.4 S.2).
//
// Inputs shared by both variants:
//   sigma    sigma_3, the standard deviation of the reading noise (e.g. sqrt of an estimate from
//            noise_variance.hpp);
//   delta_z  |z(r_{k+1}) - z(r_k)|, the field change of one step. No agent knows it: callers pass
//            an estimate, by convention step size times the estimated gradient norm
//            (delta_z_estimate()); a filtered difference of readings also works;
//   p, epsilon, m  the wanted explorable probability, the resolution, and m of Lemma 4.4.2
//            (model noise sigma_2 = sigma_3 / m).
//
// Variants:
//   Thesis: eq. (47) exactly as printed: N > 16 s^4 / (m^2 ((dz - eps)/erf^-1(p))^4 - 4 s^4).
//           (It rests on the misprinted eq. (43)/Lemma 4.4.2; note the 4th power hides the sign
//           of dz - eps, which is flagged.)
//   Exact (default): from the correct steady-state posterior variance of z of the group's
//           cooperative Kalman filter (A = I, V = sigma_2^2 I, W = sigma_3^2 I),
//           P1(N) = -s2^2/2 + (s2/2) sqrt(s2^2 + 4 s3^2 / N) (any formation centred on r_c),
//           and the coherence condition of eq. (5) with sigma replaced by sqrt(P1), as in the
//           proof of Prop. 4.4.3: P1(N) < T = ((dz - eps) / (2 erf^-1(p)))^2, which gives
//           N > s2^2 s3^2 / (T (T + s2^2)). With A = I the offsets from the centroid sum to
//           zero, so C^T C is block-diagonal and P1 does not depend on the geometry of an
//           observable formation: the closed form is the numerical answer for every formation.
//           The result is still checked by a numerical Riccati iteration of eq. (42) for the
//           actual formation (`formation` if it has n_min agents, else the default symmetric
//           one) and reported as p1_numerical.
// Both are clamped to the observable minimum (3 agents in 2D, 4 in 3D: [z, grad z] needs n + 1
// non-collinear agents) and, when require_curvature is set in 3D, to N >= 6 and N != 7 (Ch. VII,
// Prop. 7.2.4); `clamped` and `clamp_reason` say so.
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/expected.hpp"
#include "swarm/core/noise_variance.hpp"
#include "swarm/core/types.hpp"

namespace swarm::core {

enum class NminVariant { Thesis, Exact };
const char* to_string(NminVariant v);

struct NminInput {
  double sigma = 0.0;
  double delta_z = 0.0;
  double p = 0.9;
  double epsilon = 0.0;
  double m = 1.5;
  int dims = 2;
  NminVariant variant = NminVariant::Exact;
  bool require_curvature = false;  // 3D only: the Ch. VII curvature estimate (N >= 6, N != 7)
  double radius = 1.0;             // formation radius for the numerical check (exact variant)
  std::optional<MatX> formation;   // dims x n_min offsets for the numerical check; default symmetric
};

struct NminResult {
  int n_min = 0;        // the group size to form (after clamping)
  int n_unclamped = 0;  // the smallest integer N > bound
  double bound = 0.0;   // the real-valued right-hand side (N must exceed it)
  bool clamped = false;
  int observable_min = 0;
  std::string clamp_reason;
  std::string equation;  // which equation produced the bound
  NminVariant variant = NminVariant::Exact;
  double sigma_eff_required = 0.0;  // exact: sqrt(T), the largest admissible filtered std
  double p1_closed_form = 0.0;      // exact: P1(n_min) in closed form
  double p1_numerical = -1.0;       // exact: P1 of the numerical Riccati for the formation (-1 if not
                                    // run: thesis variant, sigma 0, or n_min > kNminNumericalCheckMax)
  std::string warning;              // e.g. dz <= eps under the thesis variant
};

// N_min for the given inputs. Errors: InvalidArgument (p outside (0,1), sigma < 0, m <= 0, ...),
// Infeasible (no group size makes the step coherent: dz <= eps under the exact variant, or the
// thesis's denominator m^2 X^4 - 4 s^4 <= 0).
Expected<NminResult> compute_nmin(const NminInput& in);
// The largest n_min whose numerical Riccati check compute_nmin runs (its matrices are N x N).
inline constexpr int kNminNumericalCheckMax = 512;

// The documented estimate of |z(r_{k+1}) - z(r_k)|: step size times the estimated gradient norm.
double delta_z_estimate(double step, double grad_norm_estimate);

// How nmin_from_path estimates |z(r_{k+1}) - z(r_k)| of eq. (47)/(102), which no agent knows.
//   StepTimesGradient: |r_M - r_{M-1}| times the estimated gradient norm (the default): an
//     estimate of the field's own change over the step, the quantity eq. (102) asks for;
//   ReadingDifference: |y(r_M) - y(r_{M-1})|, the difference of the last two noisy readings. This
//     is what the thesis's Sec. 6.3.3 experiment must have used (its 5 cm step changed the light
//     field by far less than the ~620 its figures imply); it is noise-dominated, so N_min varies
//     from trial to trial;
//   DifferenceRms: sqrt(mean_j (y_{j+1} - y_j)^2) over the last `window` readings, the
//     root-mean-square of the measured step differences (its expectation is about
//     sqrt(dz^2 + 2 sigma^2)). A low-variance stand-in for ReadingDifference: like it, it
//     measures the noise more than the field when dz << sigma (docs/GROUP_FORMATION.md,
//     "Which estimate a run uses").
enum class DeltaZEstimate { StepTimesGradient, ReadingDifference, DifferenceRms };
const char* to_string(DeltaZEstimate d);

// Correct steady-state posterior variance of z for N agents of a centred formation (eq. (43), corrected).
double posterior_field_variance(int n_agents, double sigma_v, double sigma_w);

// The smallest group size that is observable (2D: 3, 3D: 4, 3D with curvature: 6, skipping 7).
int observable_minimum(int dims, bool require_curvature = false);

// Alg. 4.4.4 S.2 end to end for agent `self`: estimate sigma_3 from its own readings along its
// path (the chosen estimator, default detrended), estimate delta_z (`delta_z`; DifferenceRms over
// the last `delta_z_window` readings, 0 = all of them), and compute N_min with the rest of
// `params` (its sigma and delta_z are overwritten). Needs at least two path points. An
// Infeasible error names the estimators that produced the inputs.
struct NminFromPath {
  NminResult nmin;
  NoiseVarianceEstimate noise;
  double delta_z = 0.0;
};
Expected<NminFromPath> nmin_from_path(const VecX& readings, const MatX& path, double grad_norm_estimate,
                                      NminInput params, NoiseEstimator estimator = NoiseEstimator::Detrended,
                                      const DetrendOptions& detrend = {},
                                      DeltaZEstimate delta_z = DeltaZEstimate::StepTimesGradient,
                                      int delta_z_window = 0);

// RMS of consecutive differences of the last `window` readings (0 = all); 0 with fewer than two.
double difference_rms(const VecX& readings, int window = 0);

// Alg. 4.4.4 S.2: agent `self` and its n_min - 1 nearest agents (Euclidean distance between the
// columns of `positions`; ties broken by index, so every agent computes the same group). Returns
// all agents when there are fewer than n_min. `self` comes first.
std::vector<int> nearest_group(const MatX& positions, int self, int n_min);

}  // namespace swarm::core
