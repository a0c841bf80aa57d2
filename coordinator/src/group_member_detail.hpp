#pragma once
// Helpers shared by GroupMember's sides (group_member.cpp, group_candidate.cpp,
// group_requester.cpp, group_membership.cpp); not part of the library's interface.
#include <algorithm>
#include <string>
#include <vector>

#include "swarm/messages.hpp"

namespace swarm::groups::detail {

using msg::AgentId;
using msg::GroupMessage;

inline bool contains(const std::vector<AgentId>& v, AgentId a) { return std::find(v.begin(), v.end(), a) != v.end(); }

inline bool addressed_to(const GroupMessage& m, AgentId self) {
  return m.recipients.empty() || contains(m.recipients, self);
}

// Request priority: the earlier request wins; ties go to the lower requester id.
inline bool older(double t1, AgentId a1, double t2, AgentId a2) { return t1 < t2 || (t1 == t2 && a1 < a2); }

// Total order on views of one group: higher epoch wins, then the lexicographically smaller
// member list. Every agent only ever moves to a better view, so views converge.
inline bool better_view(std::uint32_t e1, const std::vector<AgentId>& m1, std::uint32_t e2,
                        const std::vector<AgentId>& m2) {
  if (e1 != e2) return e1 > e2;
  return m1 < m2;
}

inline std::vector<AgentId> without(std::vector<AgentId> v, AgentId a) {
  v.erase(std::remove(v.begin(), v.end(), a), v.end());
  return v;
}

inline std::string ids(const std::vector<AgentId>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ",";
    s += std::to_string(v[i]);
  }
  return s + "]";
}

}  // namespace swarm::groups::detail
