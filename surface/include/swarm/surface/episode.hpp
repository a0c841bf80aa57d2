#pragma once
// A 3D level-surface curve-tracking episode (thesis Sec. 7.4) as its figures are made: per step,
// the formation's centre r_c, the agents, the team's estimates at r_c and the truth of the field
// there. A run (over DDS or in process, swarm_sim) is read into one by report::surface_episode
// from the estimates its agents published; the team itself is surface::SurfaceTeam (team.hpp).
#include <cstdint>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/surface/surface.hpp"

namespace swarm::surface {

struct SurfaceStep {
  std::uint64_t k = 0;
  Vec3 centre = Vec3::Zero();
  std::vector<Vec3> agents;
  double true_value = 0.0;                      // z(r_c), noise-free
  double estimated_value = 0.0;                 // the filter's z at r_c
  double direction_error_deg = 0.0;             // signed angle (about n) from the true to the estimated
                                                // principal direction of kappa^1, in (-90, 90]
  double kappa1 = 0.0, kappa2 = 0.0;            // estimated
  double true_kappa1 = 0.0, true_kappa2 = 0.0;  // of the level surface through r_c
  double kappa_g = 0.0;
};

struct SurfaceEpisode {
  std::vector<SurfaceStep> steps;
  std::vector<double> centre_value;     // true z(r_c) per step
  std::vector<double> direction_error;  // degrees per step
};

}  // namespace swarm::surface
