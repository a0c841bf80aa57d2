#pragma once
// Alg. 6.3.1 S.4: the agent that asks for cooperation sizes its group.
//
// It estimates its reading-noise variance from its own readings along its path (eq. (101) as
// printed, or the detrended default of core/noise_variance.hpp), estimates |grad z| as the
// least-squares slope of its last `slope_window` readings against arc length (an individual
// moves along -grad z, so the slope along its path is |grad z|; a plane fit is ill-conditioned on
// a nearly straight path), takes |z(r_k+1) - z(r_k)| = step x slope (core::nmin_from_path), and
// computes N_min (core::compute_nmin, eq. (102) as printed or the corrected form); with
// `delta_z` ReadingDifference or DifferenceRms the readings give |dz| instead (core/nmin.hpp;
// DifferenceRms over the whole path, the readings eq. (101) takes sigma from). The group is
// itself and its N_min - 1 nearest agents (core::nearest_group); all agents when there are fewer
// than N_min, or when no group size suffices (eq. (102) infeasible; `feasible` = false).
#include <string>
#include <vector>

#include "swarm/core/nmin.hpp"
#include "swarm/core/noise_variance.hpp"
#include "swarm/core/types.hpp"

namespace swarm::strategies {

struct GroupSizing {
  core::NminVariant variant = core::NminVariant::Thesis;
  double p = 0.9;
  double epsilon = 50.0;
  double m = 1.5;
  core::NoiseEstimator estimator = core::NoiseEstimator::Detrended;
  double radius = 0.2;    // formation radius for core's numerical check
  int slope_window = 21;  // readings in the |grad z| slope (memory r + 1)
  core::DeltaZEstimate delta_z = core::DeltaZEstimate::StepTimesGradient;  // |z(r_k+1) - z(r_k)|
};

struct GroupChoice {
  bool feasible = false;
  int n_min = 0;                // after clamping; 0 when not feasible
  std::vector<int> members;     // column indices of `positions`, self first
  double slope = 0.0;           // the |grad z| estimate
  double noise_variance = 0.0;  // the sigma_3^2 estimate (when feasible)
  double delta_z = 0.0;         // the |z(r_k+1) - z(r_k)| estimate (when feasible)
  double bound = 0.0;           // N_min > bound (eq. (102) or the exact form), before clamping
  std::string why;              // the error when not feasible
  std::string estimators;       // which formula and estimators sized the group (describe(sizing))
};

// "eq. (102) thesis, sigma sample_variance_eq46, |dz| reading_difference": the names a help
// request's reason and its recorded event carry (the scenario keys' spellings).
std::string describe(const GroupSizing& sizing);

// Least-squares slope |dy/ds| of the last `window` readings against arc length along `path`
// (dims x M, one column per reading); 0 with fewer than 2 readings or no motion.
double slope_along_path(const VecX& readings, const MatX& path, int window);

// readings / path: the requester's own readings and where it took them (oldest first);
// positions: dims x N current positions of every agent; self: the requester's column.
GroupChoice choose_group(const VecX& readings, const MatX& path, const MatX& positions, int self,
                         const GroupSizing& sizing);

}  // namespace swarm::strategies
