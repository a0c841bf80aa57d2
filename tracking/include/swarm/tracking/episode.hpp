#pragma once
// A bearings-only tracking episode (thesis Sec. 6.4.5, Alg. 6.4.1) as its figures are made: per
// step, the targets' true states, the agents, and every group's centre and EKF estimate. A run
// (over DDS or in process, swarm_sim) is read into one by report::tracking_episode from what its
// agents published; figures() gives the numbers the thesis reports.
#include <cstdint>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/tracking/team.hpp"
#include "swarm/tracking/tracking.hpp"

namespace swarm::tracking {

struct GroupState {
  std::uint32_t id = 0;      // the team's group id (a merged group has a new one)
  std::vector<int> members;  // agent indices
  int target = 0;            // the target it tracks
  Vec2 centre = Vec2::Zero();
  Vec4 estimate = Vec4::Zero();
  Mat4 covariance = Mat4::Identity();
  double cost = 0.0;      // eq. (117) with the estimated target position
  double distance = 0.0;  // |r_c - r_T| (its true target)
  double nees = 0.0;      // of the estimate against the true target state
};

struct TrackStep {
  std::uint64_t k = 0;
  std::vector<Vec4> targets;  // true states, in the world's order
  std::vector<Vec2> agents;
  std::vector<GroupState> groups;
};

struct TrackEpisode {
  std::vector<TrackStep> steps;
  std::vector<std::uint64_t> merge_steps;  // steps at which groups merged
  // Convenience series (the first group, which tracks target 0, or the group it merged into).
  std::vector<double> distance;        // group-target distance per step
  std::vector<double> position_error;  // |estimated - true target position| per step
  std::vector<double> speed_estimate;  // |estimated velocity| per step
};

// The same figures for one target, of its group with the lowest id (or the group it merged into).
struct TargetFigures {
  int target = 0;
  double final_distance = 0.0;
  double estimate_error = 0.0;
  double final_estimate_error = 0.0;
};
// The figures the thesis reports for a tracking run (Sec. 6.4.5), of the first group (target 0),
// and per target.
struct TrackFigures {
  double final_distance = 0.0;        // group-target distance at the last step
  double estimate_error = 0.0;        // mean |estimated - true target position| over the second half
  double final_estimate_error = 0.0;  // at the last step
  std::vector<std::uint64_t> merge_steps;
  std::vector<TargetFigures> targets;  // one per target, in the world's order
};
// Throws std::invalid_argument for an episode without steps.
TrackFigures figures(const TrackEpisode& e);

// The team of a track_bearing scenario (the group speed v of eq. (119) per step: strategy.speed,
// or the fastest target's speed, times clock.dt).
TeamParams team_params(const scenario::Scenario& s);

}  // namespace swarm::tracking
