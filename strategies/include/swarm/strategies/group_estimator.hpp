#pragma once
// The cooperative group step (thesis eq. (53) with Ch. IV), 2D fields.
//
// Once per step k the estimating member calls step(k, measurements) with one measurement per
// member (taken at step k at the member's position). The group's filter (cooperative Kalman,
// eq. (42), or H-infinity, eq. (12)-(15), from swarm_core) updates s = [z, grad z] at the
// measured centre r_c,k = mean of the members' positions:
//   first step:  s = least-squares fit of y = C s (eq. (10) without the Hessian term), P = p0 I;
//   later steps: predict with A(dr), dr = r_c,k - r_c,k-1 (eq. (9), Hessian input 0), V = v I;
//                update with C_k, W = w I (or each measurement's noise_variance when set and
//                use_measured_variance).
// The centre then moves r_c,k+1 = r_c,k - delta_1 grad/|grad| (eq. (53)), and every member's target
// is the Jacobi formation step (core/formation.hpp, eq. (37)-(41)): the shape vectors q_j move a
// fraction `formation_gain` towards those of a regular polygon of radius a (1 = straight onto it),
// the centre column is r_c,k+1, and the targets are the inverse transform.
//
// The whole state is in the msg::GroupEstimate it returns (state, covariance, step, centre,
// targets in member order, filter): any member that imports it continues with exactly the same
// results (import_state()). The SNR back-switch runs beside it in every member (switching.hpp),
// fed by predicted_reading() from the published estimate.
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/expected.hpp"
#include "swarm/core/hinf.hpp"
#include "swarm/core/kalman.hpp"
#include "swarm/core/types.hpp"
#include "swarm/messages.hpp"

namespace swarm::strategies {

enum class FilterKind { Kalman, Hinf };
const char* to_string(FilterKind f);  // "kalman" | "hinf"
// "kalman" | "hinf"; nullopt otherwise.
std::optional<FilterKind> filter_kind_from_string(const std::string& s);

struct GroupEstimatorParams {
  FilterKind filter = FilterKind::Kalman;
  double gamma = 3.0;                  // H-infinity attenuation level
  double q = 1.0;                      // Q = q I (H-infinity error weight)
  double w = 0.01;                     // W = w I (reading noise variance per member)
  double v = 0.01;                     // V = v I (model noise of eq. (9))
  double p0 = 1.0;                     // initial covariance P_0 = p0 I
  double radius = 0.2;                 // a: regular polygon radius
  double step = 0.05;                  // delta_1 of eq. (53)
  double formation_gain = 1.0;         // fraction of the shape error removed per step, (0, 1]
  double phase = 0.0;                  // angle of the first member's vertex
  bool use_measured_variance = false;  // W from Measurement::noise_variance when > 0
};

class GroupEstimator {
 public:
  // members: the group's agents in a fixed order (every member must use the same order, e.g.
  // sorted ids); they get the polygon's vertices in that order. Throws std::invalid_argument
  // for fewer than 3 members or bad parameters.
  GroupEstimator(GroupEstimatorParams p, msg::GroupId group, std::vector<msg::AgentId> members, msg::AgentId estimator);

  // One group step. `ms` holds one measurement per member (any order; extra ones are ignored).
  // Errors: NotObservable (a member's measurement missing), NotPositiveDefinite (H-infinity
  // does not exist at this gamma; the filter keeps its predicted state and the step is not
  // taken). On success the returned estimate is also export_state().
  Expected<msg::GroupEstimate> step(msg::Step k, const std::vector<msg::Measurement>& ms);

  // The last estimate (group, step, estimator, centre, value, gradient, state, covariance,
  // targets, filter). Before the first step: empty state.
  const msg::GroupEstimate& export_state() const { return last_; }
  // A fresh estimator that continues from `e` (the members are the targets' agent ids, in order).
  static Expected<GroupEstimator> import_state(const GroupEstimatorParams& p, const msg::GroupEstimate& e,
                                               msg::AgentId new_estimator);

  // The group's mean SNR of this step (SnrBackSwitch::beta()), carried in the published estimate.
  void set_snr(double beta_db) { last_.snr = beta_db; }

  bool initialised() const { return initialised_; }
  const std::vector<msg::AgentId>& members() const { return members_; }
  const GroupEstimatorParams& params() const { return p_; }
  const State2& state() const;
  const Cov2& covariance() const;

  // eq. (100): z(r_c) + (r - r_c)^T grad z(r_c) from a published estimate.
  static double predicted_reading(const msg::GroupEstimate& e, const Vec3& position);
  // The target of `agent` in `e`, if it is a member.
  static std::optional<Vec3> target_of(const msg::GroupEstimate& e, msg::AgentId agent);

 private:
  void make_filter(const State2& s, const Cov2& p);
  GroupEstimatorParams p_;
  msg::GroupId group_;
  std::vector<msg::AgentId> members_;
  msg::AgentId estimator_;
  bool initialised_ = false;
  Vec2 center_ = Vec2::Zero();
  std::optional<core::CooperativeKalman<2>> kalman_;
  std::optional<core::CooperativeHinf<2>> hinf_;
  msg::GroupEstimate last_;
  MatX desired_jacobi_;  // the regular polygon's Jacobi vectors (fixed for these members)
};

}  // namespace swarm::strategies
