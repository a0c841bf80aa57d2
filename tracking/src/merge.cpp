// The merge condition of Alg. 6.4.1 (thesis Sec. 6.4.4); see tracking.hpp for the reading.
#include <algorithm>

#include "swarm/tracking/tracking.hpp"

namespace swarm::tracking {

bool MergeCondition::push(double v) {
  bool merge = false;
  if (armed_ && !memory_.empty()) {
    const double prev = memory_.back();
    merge = v - prev > p_.k1 * prev;  // (2) fails to hold: V_{k+1} - V_k > K1 V_k
  }
  memory_.push_back(v);
  while (static_cast<int>(memory_.size()) > p_.memory + 1) memory_.pop_front();
  armed_ = false;
  if (static_cast<int>(memory_.size()) == p_.memory + 1) {  // k >= r (S4)
    const double vbar = *std::max_element(memory_.begin(), memory_.end());
    armed_ = p_.as_printed ? vbar > p_.k2 * v : vbar <= p_.k2 * v;  // (1), S5
  }
  return merge;
}

}  // namespace swarm::tracking
