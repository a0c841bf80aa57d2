#pragma once
// The groups of a tracking swarm (thesis Alg. 6.4.1, Sec. 6.4.5), pure and deterministic: the
// in-process episode (episode.hpp) and every agent process (swarm_agent's Tracking strategy)
// run this same code. Fed the bearings of one step, it runs for each group S1-S3 (the EKF of
// eq. (108), the cost eq. (117), the centre's step eq. (119), the one-sided optimal formation
// slots eq. (116)) and S4-S7 (the merge condition). Group g tracks target g mod targets, on its
// members' bearings to that target. When a group's condition fails, step() says so (due()
// names the target) and the caller merges that target's groups into one with merge(target)
// (centre = mean of the centres, filter = covariance intersection of the groups' filters): the
// in-process episode at once, an agent process once the group-formation service has committed
// the merged group.
// Agents that see the same bearings keep identical teams, so every agent of a distributed run
// knows every group's state without an estimator role (docs/ARCHITECTURE.md, "Strategies").
#include <cstdint>
#include <optional>
#include <vector>

#include "swarm/tracking/tracking.hpp"

namespace swarm::tracking {

struct TeamParams {
  int agents = 2;
  int group_size = 2;  // agents per group at k = 0 (pairs in Alg. 6.4.1)
  int targets = 1;     // group g tracks target g mod targets (at most one per group)
  bool merge = false;  // Alg. 6.4.1 S4-S7
  MergeParams merge_params;
  double dt = 0.1;                               // T of eq. (106)
  double sigma_w = 0.4;                          // R = sigma_w^2 I, eq. (105)
  double sigma_v = 0.2;                          // Q of eq. (106)
  double step = 0.01;                            // v of eq. (119): the centre's move per step
  double cost_weight = 1.0;                      // M = cost_weight I, eq. (117)
  double p0_position = 4.0, p0_velocity = 0.04;  // the first EKF covariance (diagonal)
};

// One member's bearing of a step to one target.
struct TeamBearing {
  int agent = 0;
  Vec2 position = Vec2::Zero();  // where it was taken
  double theta = 0.0;            // rad
  int target = 0;                // which target it points at (the world's order)
};

struct TeamGroup {
  std::uint32_t id = 0;        // 1, 2, ... at k = 0; a merged group gets the next free id
  std::vector<int> members;    // agent indices
  int target = 0;              // the target it tracks
  Vec2 centre = Vec2::Zero();  // r_c
  BearingEkf ekf{Vec4::Zero(), Mat4::Identity()};
  bool initialised = false;  // the EKF has its first state (the least-squares fix)
  MergeCondition merge;
  double cost = 0.0;        // eq. (117) at the last step, before the centre moved
  std::vector<Vec2> slots;  // where each member (in `members` order) goes next
};

class TrackTeam {
 public:
  // Throws std::invalid_argument when agents is not a positive multiple of group_size (>= 2),
  // when there are fewer groups than targets, when `starts` does not hold one position per
  // agent, or a parameter is out of range.
  TrackTeam(const TeamParams& p, const std::vector<Vec2>& starts);

  // One step with the bearings of that step (any subset of the agents, each at most once; a
  // member without a bearing, lost or dead, drops out of this step's update, and a group without
  // any only predicts). Returns true when the merge condition of Alg. 6.4.1 failed in a group
  // at this step (S4-S7): due() says for which targets, and the caller merges their groups
  // (merge). Nothing merges by itself.
  bool step(const std::vector<TeamBearing>& bearings);
  // The targets (ascending) whose groups' condition failed at the last step.
  const std::vector<int>& due() const { return due_; }
  // Merge the groups of `target` into one (Alg. 6.4.1 S7), in the place of the first of them, and
  // return it. Throws std::logic_error when the target has fewer than two groups. The merged
  // group keeps its members' last slots until its first step.
  const TeamGroup& merge(int target);

  const std::vector<TeamGroup>& groups() const { return groups_; }
  const TeamGroup& group_of(int agent) const;
  // Where `agent` goes next: its slot of the last step; nothing (it stays) before its group's
  // first step or when the group has no formation (its centre on the target estimate).
  std::optional<Vec2> slot_of(int agent) const;
  std::uint64_t steps() const { return steps_; }
  const TeamParams& params() const { return p_; }

 private:
  TeamParams p_;
  Mat4 f_, q_, p0_;
  std::vector<TeamGroup> groups_;
  std::vector<int> due_;
  std::uint32_t next_id_ = 1;
  std::uint64_t steps_ = 0;
};

}  // namespace swarm::tracking
