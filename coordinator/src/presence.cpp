#include "swarm/groups/presence.hpp"

namespace swarm::groups {

bool PresenceSchedule::due(const msg::Pose& p, double now_s) {
  const bool due = !any_ || p.incarnation != last_.incarnation || p.step % kEverySteps == 0 || p.mode != last_.mode ||
                   p.group_id != last_.group_id || now_s - last_s_ >= kMaxGapS;
  if (due) {
    any_ = true;
    last_ = p;
    last_s_ = now_s;
  }
  return due;
}

}  // namespace swarm::groups
