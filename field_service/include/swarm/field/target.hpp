#pragma once
// A moving target of bearings-only tracking (thesis Sec. 6.4.1): pure. The world moves it and
// hands each agent a noisy bearing to it (eq. (103)); the trackers (swarm_tracking) estimate it.
#include "swarm/core/types.hpp"

namespace swarm::field {

using TargetVec = Eigen::Matrix<double, 4, 1>;  // [x_T, y_T, xdot_T, ydot_T]

struct MovingTarget {
  Vec2 position = Vec2::Zero();  // at t = 0
  Vec2 velocity = Vec2::Zero();  // at t = 0
  double turn_rate = 0.0;        // rad/s; 0 = constant velocity (eq. (106)), else a coordinated turn
  double sigma_w = 0.4;          // bearing noise standard deviation, rad (eq. (103))
  double dt = 0.1;               // seconds per step: the target is at t = k dt at step k
};

// The target's state at time t (closed form: s(0) + t v, or the exact arc of the coordinated turn
// whose velocity rotates at turn_rate).
TargetVec target_state(const MovingTarget& m, double t);

// The bearing from `from` to `to`, atan2(y_T - y_i, x_T - x_i), in (-pi, pi] (eq. (103) without
// its noise; atan2 keeps the quadrant that the printed arctan of the quotient loses).
double bearing_to(const Vec2& to, const Vec2& from);
// An angle wrapped to (-pi, pi].
double wrap_pi(double a);

}  // namespace swarm::field
