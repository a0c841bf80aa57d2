#pragma once
// In-process episode of bearings-only tracking (thesis Sec. 6.4.5, Alg. 6.4.1) over a Scenario
// with strategy `track_bearing`: pure and deterministic for (scenario, seed); no DDS, no clock.
//
// Per step k (T = clock.dt): the target moves (constant velocity, or turning at turn_rate); each
// agent takes a bearing (eq. (103), w ~ N(0, sigma_w^2), drawn from derive_seed(seed, {agent, k}));
// each group runs its EKF on its members' bearings (eq. (108)); its centre moves by eq. (119)
// towards the estimate at speed v; its members move (at most agents.max_step per step) towards
// the optimal one-sided formation slots about the estimate (eq. (116), perpendicular for pairs);
// with merge: true each group feeds its cost eq. (117) to the Alg. 6.4.1 condition, and when any
// group asks (S7) all groups merge into one group of all agents (centre = mean of the centres,
// filter = covariance intersection of the groups' filters). The first EKF state of a group is
// the least-squares fix of its first bearings with zero velocity.
#include <cstdint>
#include <vector>

#include "swarm/scenario/scenario.hpp"
#include "swarm/tracking/tracking.hpp"

namespace swarm::tracking {

struct GroupState {
  std::vector<int> members;  // agent indices
  Vec2 centre = Vec2::Zero();
  Vec4 estimate = Vec4::Zero();
  Mat4 covariance = Mat4::Identity();
  double cost = 0.0;        // eq. (117) with the estimated target position
  double distance = 0.0;    // |r_c - r_T| (true target)
  double nees = 0.0;        // of the estimate against the true target state
};

struct TrackStep {
  std::uint64_t k = 0;
  Vec4 target = Vec4::Zero();  // true state
  std::vector<Vec2> agents;
  std::vector<GroupState> groups;
};

struct TrackEpisode {
  std::vector<TrackStep> steps;
  std::vector<std::uint64_t> merge_steps;  // steps at which groups merged
  // Convenience series (group 0, or the merged group once there is one).
  std::vector<double> distance;        // group-target distance per step
  std::vector<double> position_error;  // |estimated - true target position| per step
  std::vector<double> speed_estimate;  // |estimated velocity| per step
};

// Throws std::invalid_argument when the scenario's strategy is not track_bearing.
TrackEpisode run_episode(const scenario::Scenario& s, std::uint64_t seed);

}  // namespace swarm::tracking
