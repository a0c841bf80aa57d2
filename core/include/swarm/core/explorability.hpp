#pragma once
// Explorability of a noisy Gaussian field (thesis Ch. III): probabilities of a false walk,
// the coherence test and the supremum of the explorable probability p, and the inverse
// questions (largest noise sigma, smallest step or resolution for a wanted p).
//
// Notation: dz = z(r) - z(r0) is the true field change of one step, eps the resolution
// epsilon, sigma the standard deviation of the reading noise W ~ N(0, sigma^2); the difference
// of two readings has noise Z ~ N(0, 2 sigma^2) (Sec. 3.2.1). sigma = 0 is allowed (no noise).
#include "swarm/core/expected.hpp"

namespace swarm::core {

// eq. (3): Pr(Y(r) - Y(r0) > eps) for a step with field change dz.
double prob_rise_above(double dz, double eps, double sigma);
// eq. (2): Pr(Y(r) - Y(r0) < -eps).
double prob_fall_below(double dz, double eps, double sigma);
// eq. (4): Pr(|Y(r) - Y(r0)| <= eps).
double prob_within(double dz, double eps, double sigma);

// Def. 3.1.3: probability of a false walk of a seeking step with field change dz (dz > 0: a
// step into U+, false walk if y(r) <= y(r0) + eps; dz < 0: into U-, false walk if
// y(r) >= y(r0) - eps). Computed with erfc, so tiny probabilities keep their accuracy.
double false_walk_seeking(double dz, double eps, double sigma);
// Def. 3.1.3 (3): probability of a false walk of a strolling step, Pr(|dY| > eps).
double false_walk_strolling(double dz, double eps, double sigma);

// Def. 3.1.4 through Cor. 3.2.1: a seeking step with |dz| >= eps_plus is coherent if
// sigma < (eps_plus - eps) / (2 erf^-1(p)) (eq. (5)); equivalently Pr(FW) <= (1 - p)/2.
Expected<bool> is_coherent_seeking(double eps_plus, double eps, double sigma, double p);
// Cor. 3.2.1: a strolling step with |dz| <= eps0 is coherent if
// erf((eps - eps0)/(2 sigma)) + erf((eps + eps0)/(2 sigma)) > 1 + p (eq. (6)).
Expected<bool> is_coherent_strolling(double eps0, double eps, double sigma, double p);

// Prop. 3.2.5 (1): supremum of p for a gradient step of size `step` where the gradient norm is
// `grad_norm`: erf((step |grad z| - eps) / (2 sigma)). Negative values (no coherent step for
// any p) are returned as 0.
double p_sup_gradient(double step, double grad_norm, double eps, double sigma);
// Prop. 3.2.5 (2): supremum of p for a level-curve step: 2 erf(eps / (2 sigma)) - 1, floored at 0.
double p_sup_level_curve(double eps, double sigma);

// Inverse of eq. (5): the largest sigma for which a seeking step with field change |dz| is
// coherent at probability p. Infeasible if |dz| <= eps.
Expected<double> max_sigma_seeking(double dz, double eps, double p);
// Inverse of eq. (6): the largest sigma for which a strolling step with |dz| <= eps0 is coherent
// at probability p (bisection; closed form eps / (2 erf^-1((1+p)/2)) when eps0 = 0).
Expected<double> max_sigma_strolling(double eps0, double eps, double p);
// Inverse of Prop. 3.2.5 (1): the smallest gradient step (eps + 2 sigma erf^-1(p)) / |grad z|
// whose p_sup reaches p.
Expected<double> min_step_seeking(double grad_norm, double eps, double sigma, double p);
// Inverse of Prop. 3.2.5 (2): the smallest resolution 2 sigma erf^-1((1+p)/2) at which a
// level-curve step is coherent with probability p.
Expected<double> min_resolution_strolling(double sigma, double p);

}  // namespace swarm::core
