// GroupMember: the decentralised group-formation state machine. See docs/GROUP_FORMATION.md for
// the protocol and the argument for its safety and liveness. This file holds the plumbing, the
// queries, the inputs and the timer; the three sides of the protocol are in
// group_candidate.cpp (answering requests), group_requester.cpp (running a request or a
// recruit) and group_membership.cpp (a committed group: heartbeats, views, leaving, merging).
#include "swarm/groups/group_member.hpp"

#include <algorithm>
#include <utility>

#include "group_member_detail.hpp"

namespace swarm::groups {

using msg::AgentId;
using msg::GroupMessage;
using msg::GroupMsgKind;
using namespace detail;

const char* to_string(Role r) {
  switch (r) {
    case Role::Free: return "free";
    case Role::Requesting: return "requesting";
    case Role::Reserved: return "reserved";
    case Role::Member: return "member";
  }
  return "unknown";
}

const char* to_string(GroupEvent::Kind k) {
  using K = GroupEvent::Kind;
  switch (k) {
    case K::Committed: return "committed";
    case K::Refused: return "refused";
    case K::Joined: return "joined";
    case K::Recruited: return "recruited";
    case K::MemberLost: return "member_lost";
    case K::BelowMin: return "below_min";
    case K::EstimatorMoved: return "estimator_moved";
    case K::Removed: return "removed";
    case K::Dissolved: return "dissolved";
    case K::Merged: return "merged";
  }
  return "unknown";
}

GroupMember::GroupMember(AgentId self, Config cfg) : self_(self), cfg_(cfg) {
  if (cfg_.restart_quiet_s < 0) cfg_.restart_quiet_s = cfg_.lease_s + cfg_.clock_margin_s;
  if (cfg_.observable_min < 1) cfg_.observable_min = 1;
}

// ---------------------------------------------------------------------------------------------
// plumbing

void GroupMember::boot(double now) {
  if (booted_) return;
  booted_ = true;
  last_tick_ = now;
  available_after_ = now + cfg_.restart_quiet_s;
}

msg::GroupMessage GroupMember::make(GroupMsgKind k, std::vector<AgentId> to, double now) const {
  GroupMessage m;
  m.sender = self_;
  m.kind = k;
  m.recipients = std::move(to);
  m.step = step_;
  m.time_s = protocol_time(now);
  return m;
}

void GroupMember::send(GroupMessage m) {
  if (m.kind == GroupMsgKind::Accept || m.kind == GroupMsgKind::Heartbeat || m.kind == GroupMsgKind::Commit)
    last_grant_sent_ = std::max(last_grant_sent_, m.time_s);
  if (m.recipients.empty()) return;  // the protocol never broadcasts: nobody to tell
  m.seq = (static_cast<std::uint64_t>(cfg_.incarnation) << 32) | ++seq_;
  outbox_.push_back(std::move(m));
}

void GroupMember::emit(GroupEvent::Kind k, double now, std::string reason, std::vector<AgentId> subjects,
                       std::uint64_t request_id) {
  GroupEvent e;
  e.kind = k;
  e.time_s = now;
  e.reason = std::move(reason);
  e.subjects = std::move(subjects);
  e.request_id = request_id;
  if (group_) {
    e.group_id = group_->view.group_id;
    e.epoch = group_->view.epoch;
    e.members = group_->view.members;
    e.n_min = group_->view.n_min;
    if (!request_id) e.request_id = group_->request_id;
  } else if (pending_) {
    e.group_id = pending_->group_id;
    e.n_min = pending_->n_min;
    if (!request_id) e.request_id = pending_->request_id;
  }
  events_.push_back(std::move(e));
}

void GroupMember::announce(double now, const std::string& change, const std::string& reason, bool dissolved) {
  if (!group_) return;
  msg::GroupState s;
  s.group_id = group_->view.group_id;
  s.epoch = group_->view.epoch;
  s.members = group_->view.members;
  s.estimator_id = leader(now);
  s.n_min = group_->view.n_min;
  s.formed_step = group_->view.formed_step;
  s.step = step_;
  s.dissolved = dissolved;
  s.change = change;
  s.reason = reason;
  announcements_.push_back(std::move(s));
}

std::vector<msg::GroupMessage> GroupMember::take_outbox() { return std::exchange(outbox_, {}); }
std::vector<msg::GroupState> GroupMember::take_announcements() { return std::exchange(announcements_, {}); }
std::vector<GroupEvent> GroupMember::take_events() { return std::exchange(events_, {}); }

// We gave grants (Accept / Heartbeat / Commit) to someone who may still count us: wait until the
// last of them has expired before promising ourselves to anyone else. The wait is counted on
// `now`: in lock-step the protocol's time stands still within a step, and a requester waits in
// its step for an agent just released by a dissolved group (Config::step_s).
void GroupMember::cool_down(double now) {
  const double left = last_grant_sent_ + cfg_.lease_s + cfg_.clock_margin_s - protocol_time(now);
  available_after_ = std::max(available_after_, now + left);
}

// ---------------------------------------------------------------------------------------------
// queries

std::optional<GroupView> GroupMember::group() const {
  if (!group_ || role_ != Role::Member) return std::nullopt;
  GroupView v = group_->view;
  v.estimator = leader(last_tick_);
  return v;
}

std::optional<msg::GroupId> GroupMember::reserved_for() const {
  if (role_ != Role::Reserved || !reservation_) return std::nullopt;
  return reservation_->group_id;
}

bool GroupMember::grant_valid(AgentId a, double now) const {
  if (!group_) return false;
  auto it = group_->grant.find(a);
  if (it == group_->grant.end()) return false;
  auto p = peers_.find(a);
  if (p != peers_.end() && p->second.lost) return false;
  if (it->second + cfg_.lease_s > protocol_time(now)) return true;
  // Lock-step: the protocol's messages travel beside the world's barrier, not in it, so a
  // heartbeat can reach us several fast steps late; a grant also holds for lease_s of our own
  // clock after it came (Group::added), and expires only once both have run out.
  if (cfg_.step_s <= 0) return false;
  const auto ad = group_->added.find(a);
  return ad != group_->added.end() && now - ad->second < cfg_.lease_s;
}

bool GroupMember::counts(AgentId a, double now) const {
  if (role_ != Role::Member || !group_ || !contains(group_->view.members, a)) return false;
  return a == self_ || grant_valid(a, now);
}

std::vector<AgentId> GroupMember::counted_members(double now) const {
  std::vector<AgentId> out;
  if (role_ != Role::Member || !group_) return out;
  for (AgentId a : group_->view.members)
    if (a == self_ || grant_valid(a, now)) out.push_back(a);
  return out;
}

AgentId GroupMember::leader(double now) const {
  AgentId best = self_;
  if (!group_) return best;
  for (AgentId a : group_->view.members)
    if (a < best && grant_valid(a, now)) best = a;
  return best;
}

bool GroupMember::is_estimator(double now) const { return role_ == Role::Member && leader(now) == self_; }

// ---------------------------------------------------------------------------------------------
// inputs

// If we sent no grant for longer than a lease (the process was paused or starved), every holder
// has stopped counting us: we are no longer a member, nor reserved.
void GroupMember::check_silence(double now) {
  const double t = protocol_time(now);
  // Lock-step: silent in both times (Group::last_hb_sent is our clock's time of our last heartbeat).
  const bool both = cfg_.step_s > 0;
  if (role_ == Role::Member && group_ && t >= last_grant_sent_ + cfg_.lease_s &&
      (!both || now >= group_->last_hb_sent + cfg_.lease_s)) {
    leave_group(now, GroupEvent::Kind::Removed,
                "silent for " + std::to_string(t - last_grant_sent_) +
                    " s, longer than the lease (paused?): no longer counted");
  }
  if (role_ == Role::Reserved && reservation_ && t >= reservation_->accept_granted + cfg_.lease_s &&
      !reservation_->withdrawing && (!both || now >= reservation_->last_accept_sent + cfg_.lease_s)) {
    release_reservation(now, true, "silent longer than the lease");
  }
}

void GroupMember::on_pose(const msg::Pose& p, double now) {
  boot(now);
  if (p.agent_id == self_) {
    self_pos_ = p.position;
    return;
  }
  auto& peer = peers_[p.agent_id];
  const bool known = peer.pose_time_s > -1e299;
  if (known && p.incarnation > peer.incarnation) peer_gone(p.agent_id, now, "restarted");
  if (known && p.incarnation < peer.incarnation) return;  // a stale sample of a past life
  peer.position = p.position;
  peer.group_id = p.group_id;
  peer.pose_time_s = now;
  peer.incarnation = p.incarnation;
  peer.lost = false;
}

void GroupMember::on_peer_lost(AgentId peer, double now) {
  boot(now);
  if (peer == self_) return;
  peer_gone(peer, now, "lost (transport liveliness)");
}

void GroupMember::peer_gone(AgentId a, double now, const std::string& why) {
  peers_[a].lost = true;
  if (group_) {
    group_->grant.erase(a);
    if (role_ == Role::Member && contains(group_->view.members, a) && leader(now) == self_)
      remove_members({a}, now, "member " + std::to_string(a) + " " + why);
  }
  if (pending_) {
    auto it = pending_->cands.find(a);
    if (it != pending_->cands.end() && it->second.state != CandState::Released) {
      it->second.state = CandState::Refused;
      it->second.reason = why;
    }
  }
  if (role_ == Role::Reserved && reservation_ && reservation_->requester == a)
    release_reservation(now, true, "requester " + why);
  if (waiting_ && waiting_->requester == a) waiting_.reset();
}

void GroupMember::on_message(const GroupMessage& m, double now) {
  boot(now);
  if (m.sender == self_) return;
  auto& last = last_seq_[m.sender];
  if (m.seq <= last) return;  // duplicate or overtaken (reordering is treated as loss)
  const bool restarted = last != 0 && (m.seq >> 32) > (last >> 32);
  last = m.seq;
  if (restarted) peer_gone(m.sender, now, "restarted");
  peers_[m.sender].lost = false;
  if (!addressed_to(m, self_)) return;
  check_silence(now);
  switch (m.kind) {
    case GroupMsgKind::Request: handle_request(m, now); break;
    case GroupMsgKind::Accept:
    case GroupMsgKind::Refuse: handle_answer(m, now); break;
    case GroupMsgKind::Commit:
    case GroupMsgKind::Heartbeat: handle_commit_or_heartbeat(m, now); break;
    case GroupMsgKind::Abort: handle_abort(m, now); break;
    case GroupMsgKind::Leave: handle_leave(m, now); break;
    case GroupMsgKind::Dissolve: handle_dissolve(m, now); break;
    case GroupMsgKind::Merge: handle_merge(m, now); break;
  }
}

// ---------------------------------------------------------------------------------------------
// timers

void GroupMember::tick(double now) {
  boot(now);
  check_silence(now);
  last_tick_ = now;
  candidate_tick(now);
  if (pending_) drive_pending(now);
  if (role_ == Role::Member && group_) member_tick(now);
}

}  // namespace swarm::groups
