#include "swarm/groups/group_member.hpp"

namespace swarm::groups {

const char* to_string(Role r) {
  switch (r) {
    case Role::Free: return "free";
    case Role::Requesting: return "requesting";
    case Role::Reserved: return "reserved";
    case Role::Member: return "member";
  }
  return "unknown";
}

}  // namespace swarm::groups
