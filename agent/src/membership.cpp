#include "swarm/agent/membership.hpp"

namespace swarm::agent {

Membership membership_of(const groups::GroupMember& m, std::uint64_t refused, const std::string& refusal) {
  Membership out;
  assign_membership(out, m, refused, refusal);
  return out;
}

void assign_membership(Membership& out, const groups::GroupMember& m, std::uint64_t refused,
                       const std::string& refusal) {
  switch (m.role()) {
    case groups::Role::Free: out.role = Membership::Role::Free; break;
    case groups::Role::Requesting: out.role = Membership::Role::Requesting; break;
    case groups::Role::Reserved: out.role = Membership::Role::Reserved; break;
    case groups::Role::Member: out.role = Membership::Role::Member; break;
  }
  if (const groups::GroupView* g = m.group_view()) {
    out.group_id = g->group_id;
    out.epoch = g->epoch;
    out.members = g->members;
    out.estimator = m.group_estimator();
    out.n_min = g->n_min;
  } else {
    out.group_id = 0;
    out.epoch = 0;
    out.members.clear();
    out.estimator = 0;
    out.n_min = 0;
  }
  out.refused = refused;
  out.refusal = refusal;
}

groups::Config group_config(const AgentConfig& agent, bool lockstep) {
  groups::Config c;
  c.incarnation = agent.incarnation;
  c.observable_min = agent.strategy == Strategy::Tracking ? 2 : agent.dims == 3 ? 4 : 3;
  if (lockstep) {
    // The protocol's time is the world step's (k * dt), the same in every process and in the
    // in-process bus: a process stopped or starved while the world waits for it keeps its grants,
    // and the answer waits stand still within a step (docs/GROUP_FORMATION.md, "Time").
    c.step_s = agent.dt;
    // The requester's own choice of candidates is waited for 15 steps, not 3.
    c.preferred_timeout_s = 1.5;
  }
  return c;
}

}  // namespace swarm::agent
