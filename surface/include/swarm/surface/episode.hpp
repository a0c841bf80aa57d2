#pragma once
// In-process episode of 3D level-surface curve tracking (thesis Sec. 7.4) over a Scenario with
// strategy `surface_curve` (field cylinder3d or ellipsoid3d): pure, deterministic for (scenario,
// seed); no DDS, no clock.
//
// Per step k: the N agents sit in the Fig. 38 layout about the centre r_c (ideal formation
// control, as Sec. 7.2.2 assumes: "we assume that all such formation control goals have been
// achieved"), the in-plane agents turned `orientation` (pi/8) from the estimated principal
// direction of kappa^1 about the filter's normal, on alternate sides on even and odd steps; each
// takes a noisy reading (the scenario's noise, drawn from derive_seed(seed, {agent, k})); the 3D
// cooperative Kalman filter (core::CooperativeKalman<3>, eq. (42)) updates [z, grad z] at r_c with
// the Hessian of the last step as its input, and its gradient gives the normal n; each in-plane
// agent's height below the level surface of the centre agent's reading, (y_i - y_N) / |grad z|
// (the search of Alg. 7.2.1; y_N smoothed along the path, see team.cpp), enters a fit with
// forgetting (1 - smoothing) of a tilt (a random walk) plus a quadratic form (one step's
// readings are far too noisy for curvature; the tilt term separates the filter's normal error from the anisotropic curvature, which three agents at 120
// degrees cannot tell apart, see episode.cpp); Alg. 7.2.1 on the fitted, tilt-free surface points
// of the current and previous agent directions gives the principal frame and curvatures,
// Alg. 7.2.3 the geodesic curvature (running mean), eq. (151)-(154) the Hessian; the steering law
// eq. (130) with f(z) = level_gain (z - C), alpha = x1 . X1, turns the centre's frame, which
// advances `speed` per step.
#include <cstdint>
#include <vector>

#include "swarm/scenario/scenario.hpp"
#include "swarm/surface/surface.hpp"

namespace swarm::surface {

struct SurfaceStep {
  std::uint64_t k = 0;
  Vec3 centre = Vec3::Zero();
  std::vector<Vec3> agents;
  double true_value = 0.0;       // z(r_c), noise-free
  double estimated_value = 0.0;  // the filter's z at r_c
  double direction_error_deg = 0.0;  // signed angle (about n) from the true to the estimated
                                     // principal direction of kappa^1, in (-90, 90]
  double kappa1 = 0.0, kappa2 = 0.0;            // estimated
  double true_kappa1 = 0.0, true_kappa2 = 0.0;  // of the level surface through r_c
  double kappa_g = 0.0;
};

struct SurfaceEpisode {
  std::vector<SurfaceStep> steps;
  std::vector<double> centre_value;      // true z(r_c) per step
  std::vector<double> direction_error;   // degrees per step
};

// Throws std::invalid_argument when the strategy is not surface_curve, the field is not 3D, or
// the layout is refused (N < 6, N = 7 symmetric: the fig38_layout error's message).
SurfaceEpisode run_episode(const scenario::Scenario& s, std::uint64_t seed);

}  // namespace swarm::surface
