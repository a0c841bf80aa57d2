#pragma once
// Estimators of an agent's reading-noise variance sigma_3^2 from its own readings along its
// path (Alg. 4.4.4 S.2, Alg. 6.3.1 S.4).
//
// Erratum (MISSION.md): the thesis's sample variance, eq. (46)/(101), mixes the field's own
// variation along the path with the noise, so it over-estimates sigma_3^2 whenever the agent
// moves through a gradient. The default here is a detrended estimator: the residual variance of
// a polynomial fit of the readings against arc length along the path (unbiased, RSS / dof),
// optionally over consecutive windows so that the fit stays local.
#include <string>

#include "swarm/core/expected.hpp"
#include "swarm/core/types.hpp"

namespace swarm::core {

enum class NoiseEstimator {
  SampleVariance,  // eq. (46) as printed: (1/M) sum (y_j - mean y)^2
  Detrended,       // default: residuals of a local polynomial fit along the path
};
const char* to_string(NoiseEstimator e);

struct DetrendOptions {
  int degree = 2;  // 1 = local linear, 2 = local quadratic fit
  int window = 0;  // readings per local fit (0 = one fit over the whole path); windows are consecutive
};

struct NoiseVarianceEstimate {
  double variance = 0.0;
  int dof = 0;  // degrees of freedom behind the estimate
  NoiseEstimator estimator = NoiseEstimator::Detrended;
  std::string method;  // human-readable: which equation / fit was used
};

// eq. (46): (1/M) sum_j (y_j - (1/M) sum_l y_l)^2. Needs M >= 2.
Expected<NoiseVarianceEstimate> sample_variance_eq46(const VecX& readings);

// Residual variance of a polynomial fit y ~ poly(s) along the path parameter s (arc length or
// time). Needs at least degree + 2 readings per window.
Expected<NoiseVarianceEstimate> detrended_variance(const VecX& readings, const VecX& s, const DetrendOptions& opt = {});

// Cumulative arc length along a path whose points are the columns of `path` (any dimension).
VecX arc_length(const MatX& path);

// Dispatch: the estimator `e` on readings taken at the columns of `path`.
Expected<NoiseVarianceEstimate> estimate_noise_variance(const VecX& readings, const MatX& path,
                                                        NoiseEstimator e = NoiseEstimator::Detrended,
                                                        const DetrendOptions& opt = {});

}  // namespace swarm::core
