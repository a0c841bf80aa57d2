#pragma once
// When an agent republishes its pose on swarm/presence (dds::PresenceTopic): the lower-rate copy
// that the group service of a peer that does not read every step's pose picks candidates from.
// Pure: the caller passes the time.
#include "swarm/messages.hpp"

namespace swarm::groups {

class PresenceSchedule {
 public:
  // Every this many steps (lock-step runs stay cheap at any step rate)...
  static constexpr msg::Step kEverySteps = 5;
  // ...and at least this often, well inside Config::pose_stale_s (1 s), after which a peer's
  // position is no longer used to pick candidates (a 1 Hz wall-clock run publishes every step).
  static constexpr double kMaxGapS = 0.5;

  // True if pose `p` (published at now_s) should also go out as presence: the first one, a new
  // incarnation, every kEverySteps-th step, a change of mode or group (a peer must not recruit an
  // agent that has just joined a group), or kMaxGapS since the last. Records it when true.
  bool due(const msg::Pose& p, double now_s);

 private:
  bool any_ = false;
  msg::Pose last_;
  double last_s_ = 0.0;
};

}  // namespace swarm::groups
