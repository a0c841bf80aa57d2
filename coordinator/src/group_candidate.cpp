// GroupMember's candidate side: answering others' requests (accept, refuse, preempt, withdraw)
// and holding a reservation until its Commit or Abort. docs/GROUP_FORMATION.md.
#include "swarm/groups/group_member.hpp"

#include <algorithm>
#include <utility>

#include "group_member_detail.hpp"

namespace swarm::groups {

using msg::AgentId;
using msg::GroupMessage;
using msg::GroupMsgKind;
using namespace detail;

void GroupMember::accept(AgentId requester, std::uint64_t request_id, msg::GroupId gid, double prio,
                         std::uint32_t n_min, double now) {
  role_ = Role::Reserved;
  Reservation r;
  r.requester = requester;
  r.request_id = request_id;
  r.group_id = gid;
  r.prio_time = prio;
  r.n_min = n_min;
  r.last_heard = protocol_time(now);
  reservation_ = r;
  if (waiting_ && waiting_->request_id == request_id) waiting_.reset();
  send_accept(now);
}

// (Re)send our acceptance of the reservation: a grant to its requester.
void GroupMember::send_accept(double now) {
  auto& r = *reservation_;
  r.last_accept_sent = now;
  r.accept_granted = protocol_time(now);
  auto a = make(GroupMsgKind::Accept, {r.requester}, now);
  a.request_id = r.request_id;
  a.group_id = r.group_id;
  a.n_min = r.n_min;
  send(std::move(a));
}

// Ask the requester of our reservation to release us (epoch 0: not a member leaving).
void GroupMember::send_withdraw(double now, std::string why) {
  auto& r = *reservation_;
  r.last_withdraw_sent = now;
  auto l = make(GroupMsgKind::Leave, {r.requester}, now);
  l.request_id = r.request_id;
  l.group_id = r.group_id;
  l.epoch = 0;
  l.reason = std::move(why);
  send(std::move(l));
}

void GroupMember::release_reservation(double now, bool cool, const std::string& /*why*/) {
  if (cool) cool_down(now);
  reservation_.reset();
  if (role_ == Role::Reserved) role_ = Role::Free;
}

void GroupMember::handle_request(const GroupMessage& m, double now) {
  auto refuse = [&](std::string why) {
    auto r = make(GroupMsgKind::Refuse, {m.sender}, now);
    r.request_id = m.request_id;
    r.group_id = m.group_id;
    r.reason = std::move(why);
    send(std::move(r));
  };
  if (role_ == Role::Reserved && reservation_) {
    auto& res = *reservation_;
    if (res.requester == m.sender && res.request_id == m.request_id) {
      res.last_heard = protocol_time(now);
      if (!res.withdrawing) send_accept(now);
      return;
    }
    if (res.requester == m.sender && !res.withdrawing) {
      // A requester runs one request at a time: its new request ends the old one, for which it
      // does not count us (we are not in any view of it, or it would not ask).
      release_reservation(now, false, "superseded by the requester's new request");
      // fall through to the Free case
    } else if (older(m.time_s, m.sender, res.prio_time, res.requester)) {
      // Preemption (wound-wait): an older request wounds the younger reservation. We ask the
      // younger requester to release us and answer the older one once released (or once our
      // grant to the younger one has expired).
      if (!res.withdrawing) {
        res.withdrawing = true;
        send_withdraw(now, "preempted by older request " + std::to_string(m.request_id) + " of agent " +
                               std::to_string(m.sender));
      }
      if (!waiting_ || older(m.time_s, m.sender, waiting_->prio_time, waiting_->requester))
        waiting_ = Waiting{{m.sender, m.request_id, m.group_id, m.time_s, m.n_min}, protocol_time(now)};
      else if (waiting_->request_id == m.request_id)
        waiting_->heard = protocol_time(now);
      return;
    } else {
      refuse("reserved for older request " + std::to_string(res.request_id) + " of agent " +
             std::to_string(res.requester));
      return;
    }
  }
  if (role_ == Role::Member && group_) {
    refuse("member of group " + std::to_string(group_->view.group_id));
    return;
  }
  if (role_ == Role::Requesting) {
    refuse("requesting a group of its own");
    return;
  }
  // Free.
  if (quiet(now)) return;  // not yet free to promise anything: stay silent, the requester resends
  if (waiting_ && protocol_time(now) - waiting_->heard <= cfg_.reserve_timeout_s &&
      waiting_->request_id != m.request_id && older(waiting_->prio_time, waiting_->requester, m.time_s, m.sender)) {
    const Waiting w = *waiting_;
    accept(w.requester, w.request_id, w.group_id, w.prio_time, w.n_min, now);
    refuse("reserved for older request " + std::to_string(w.request_id) + " of agent " + std::to_string(w.requester));
    return;
  }
  accept(m.sender, m.request_id, m.group_id, m.time_s, m.n_min, now);
}

void GroupMember::handle_abort(const GroupMessage& m, double now) {
  if (role_ != Role::Reserved || !reservation_) return;
  if (reservation_->requester != m.sender || reservation_->request_id != m.request_id) return;
  // Only the requester holds our acceptance (grants to it), and it sends Abort only after it
  // stopped counting us: we are free at once.
  release_reservation(now, false, "released: " + m.reason);
  if (waiting_ && protocol_time(now) - waiting_->heard <= cfg_.reserve_timeout_s && !quiet(now)) {
    const Waiting w = *waiting_;
    accept(w.requester, w.request_id, w.group_id, w.prio_time, w.n_min, now);
  }
}

// A reservation's timers: the requester's silence, our withdrawal's expiry, the renewal of our
// acceptance; then a waiting older request is accepted once we are free.
void GroupMember::candidate_tick(double now) {
  const double t = protocol_time(now);
  if (role_ == Role::Reserved && reservation_) {
    auto& r = *reservation_;
    if (t - r.last_heard > cfg_.reserve_timeout_s) {
      release_reservation(now, true, "requester silent");
    } else if (r.withdrawing) {
      if (t - r.accept_granted >= cfg_.lease_s && (cfg_.step_s <= 0 || now - r.last_accept_sent >= cfg_.lease_s)) {
        // our acceptance has expired: nobody can count us any more
        release_reservation(now, true, "withdrawal unanswered");
      } else if (now - r.last_withdraw_sent >= cfg_.retransmit_s) {
        send_withdraw(now, "preempted by an older request");
      }
    } else if (now - r.last_accept_sent >= cfg_.retransmit_s) {
      send_accept(now);  // renew our acceptance (and recover a lost Abort or Commit)
    }
  }
  if (waiting_ && t - waiting_->heard > cfg_.reserve_timeout_s) waiting_.reset();
  if (role_ == Role::Free && waiting_ && !quiet(now)) {
    const Waiting w = *waiting_;
    accept(w.requester, w.request_id, w.group_id, w.prio_time, w.n_min, now);
  }
}

}  // namespace swarm::groups
