// GroupMember: the decentralised group-formation state machine. See docs/GROUP_FORMATION.md for
// the protocol and the argument for its safety and liveness.
#include "swarm/groups/group_member.hpp"

#include <algorithm>
#include <utility>

namespace swarm::groups {

using msg::AgentId;
using msg::GroupMessage;
using msg::GroupMsgKind;

namespace {

bool contains(const std::vector<AgentId>& v, AgentId a) { return std::find(v.begin(), v.end(), a) != v.end(); }

bool addressed_to(const GroupMessage& m, AgentId self) { return m.recipients.empty() || contains(m.recipients, self); }

// Request priority: the earlier request wins; ties go to the lower requester id.
bool older(double t1, AgentId a1, double t2, AgentId a2) { return t1 < t2 || (t1 == t2 && a1 < a2); }

// Total order on views of one group: higher epoch wins, then the lexicographically smaller
// member list. Every agent only ever moves to a better view, so views converge.
bool better_view(std::uint32_t e1, const std::vector<AgentId>& m1, std::uint32_t e2, const std::vector<AgentId>& m2) {
  if (e1 != e2) return e1 > e2;
  return m1 < m2;
}

std::vector<AgentId> without(std::vector<AgentId> v, AgentId a) {
  v.erase(std::remove(v.begin(), v.end(), a), v.end());
  return v;
}

std::string ids(const std::vector<AgentId>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ",";
    s += std::to_string(v[i]);
  }
  return s + "]";
}

}  // namespace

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

void GroupMember::send_abort(std::vector<AgentId> to, std::uint64_t request_id, msg::GroupId gid, std::string why,
                             double now) {
  auto a = make(GroupMsgKind::Abort, std::move(to), now);
  a.request_id = request_id;
  a.group_id = gid;
  a.reason = std::move(why);
  send(std::move(a));
}

// Release every candidate of `p` that is asked or has accepted (it may still think it is ours).
void GroupMember::release_open(const Pending& p, std::string why, double now) {
  std::vector<AgentId> rel;
  for (const auto& [id, c] : p.cands)
    if (c.state == CandState::Asked || c.state == CandState::Accepted) rel.push_back(id);
  send_abort(std::move(rel), p.request_id, p.group_id, std::move(why), now);
}

std::uint64_t GroupMember::next_request_id() {
  ++request_counter_;
  return (static_cast<std::uint64_t>(self_) << 32) | (static_cast<std::uint64_t>(cfg_.incarnation & 0xFFFFu) << 16) |
         (request_counter_ & 0xFFFFu);
}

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

Vec3 GroupMember::reference_position() const {
  if (!group_) return self_pos_;
  Vec3 sum = self_pos_;
  int n = 1;
  for (AgentId a : group_->view.members) {
    if (a == self_) continue;
    auto p = peers_.find(a);
    if (p == peers_.end()) continue;
    sum += p->second.position;
    ++n;
  }
  return sum / n;
}

std::vector<AgentId> GroupMember::free_candidates(const Pending& p, double now) const {
  const Vec3 ref = reference_position();
  std::vector<std::pair<double, AgentId>> c;
  for (const auto& [id, peer] : peers_) {
    if (id == self_ || peer.lost || peer.group_id != 0) continue;
    if (now - peer.pose_time_s > cfg_.pose_stale_s) continue;
    if (p.cands.count(id)) continue;
    if (group_ && contains(group_->view.members, id)) continue;
    c.emplace_back((peer.position - ref).squaredNorm(), id);
  }
  std::sort(c.begin(), c.end());
  std::vector<AgentId> out;
  for (const auto& x : c) out.push_back(x.second);
  return out;
}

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
// candidate side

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

// Our group's view to another group's leader (a merge proposal or answer).
void GroupMember::send_merge(AgentId to, std::string why, double now) {
  auto& g = *group_;
  auto r = make(GroupMsgKind::Merge, {to}, now);
  r.group_id = g.view.group_id;
  r.epoch = g.view.epoch;
  r.members = g.view.members;
  r.n_min = g.view.n_min;
  r.reason = std::move(why);
  send(std::move(r));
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

// ---------------------------------------------------------------------------------------------
// requester side

void GroupMember::request_help(std::uint32_t n_min, double now, std::string reason, std::vector<AgentId> preferred) {
  boot(now);
  check_silence(now);
  if (role_ != Role::Free) {
    std::string why = std::string("cannot request help while ") + to_string(role_);
    if (group_) why += " of group " + std::to_string(group_->view.group_id);
    emit(GroupEvent::Kind::Refused, now, why);
    return;
  }
  const std::uint32_t n = std::max(n_min, cfg_.observable_min);
  Pending p;
  p.request_id = next_request_id();
  p.group_id = p.request_id;
  p.prio_time = protocol_time(now);
  p.n_min = n;
  p.want = n - 1;
  p.started = std::max(now, available_after_);
  p.deadline = protocol_time(now) + (p.started - now) + cfg_.request_timeout_s;
  p.reason = std::move(reason);
  p.preferred = std::move(preferred);
  if (n != n_min)
    p.reason += " (N_min " + std::to_string(n_min) + " clamped to the observable minimum " +
                std::to_string(cfg_.observable_min) + ")";
  pending_ = std::move(p);
  role_ = Role::Requesting;
  if (pending_->want == 0) {
    finish_pending_commit(now);
    return;
  }
  drive_pending(now);
}

void GroupMember::start_recruit(std::uint32_t want, double now, const std::string& why, std::vector<AgentId> preferred,
                                bool merge) {
  if (!group_ || want == 0) return;
  if (pending_) release_open(*pending_, "recruit replaced", now);
  Pending p;
  p.request_id = next_request_id();
  p.group_id = group_->view.group_id;
  p.prio_time = protocol_time(now);
  p.n_min = group_->view.n_min;
  p.want = want;
  p.recruit = true;
  p.merge = merge;
  p.preferred = std::move(preferred);
  p.started = now;
  p.deadline = protocol_time(now) + cfg_.request_timeout_s + (merge ? cfg_.lease_s + cfg_.clock_margin_s : 0.0);
  p.reason = why;
  pending_ = std::move(p);
  drive_pending(now);
}

void GroupMember::handle_answer(const GroupMessage& m, double now) {
  if (!pending_ || pending_->request_id != m.request_id) {
    if (m.kind != GroupMsgKind::Accept) return;
    if (role_ == Role::Member && group_ && m.group_id == group_->view.group_id &&
        contains(group_->view.members, m.sender)) {
      // A late acceptance from someone we committed: it is still waiting for the Commit.
      group_->grant[m.sender] = std::max(group_->grant[m.sender], m.time_s);
      if (cfg_.step_s > 0) group_->added[m.sender] = now;
      send_heartbeat(now, {m.sender});
      return;
    }
    send_abort({m.sender}, m.request_id, m.group_id, "request no longer open", now);
    return;
  }
  Pending& p = *pending_;
  auto it = p.cands.find(m.sender);
  if (it == p.cands.end()) {
    if (m.kind == GroupMsgKind::Accept) send_abort({m.sender}, m.request_id, m.group_id, "not asked", now);
    return;
  }
  Cand& c = it->second;
  if (m.kind == GroupMsgKind::Accept) {
    std::uint32_t accepted = 0;
    for (auto& [id, x] : p.cands) accepted += x.state == CandState::Accepted;
    if (c.state == CandState::Released || (c.state != CandState::Accepted && accepted >= p.want)) {
      c.state = CandState::Released;
      send_abort({m.sender}, m.request_id, m.group_id, "enough members", now);
    } else {
      c.state = CandState::Accepted;
      c.grant_time = std::max(c.grant_time, m.time_s);
    }
  } else {  // Refuse
    if (c.state == CandState::Released) return;
    if (p.merge && contains(p.preferred, m.sender)) return;  // still dissolving its old group
    c.state = CandState::Refused;
    c.reason = m.reason;
    // Reserved for an older request, or requesting: it may be free again soon; a member is not.
    const bool transient = m.reason.rfind("reserved", 0) == 0 || m.reason.rfind("requesting", 0) == 0;
    c.retry_at = transient ? now + cfg_.candidate_timeout_s : 1e300;
  }
  drive_pending(now);
}

double GroupMember::answer_wait(const Pending& p, AgentId candidate) const {
  if (cfg_.preferred_timeout_s > cfg_.candidate_timeout_s && contains(p.preferred, candidate))
    return cfg_.preferred_timeout_s;
  return cfg_.candidate_timeout_s;
}

void GroupMember::drive_pending(double now) {
  if (!pending_) return;
  Pending& p = *pending_;
  const double t = protocol_time(now);
  // Acceptances whose grant ran out no longer count: the candidate may have given up on us.
  for (auto& [id, c] : p.cands)
    if (c.state == CandState::Accepted && c.grant_time + cfg_.lease_s <= t) {
      c.state = CandState::Asked;
      c.first_asked = t;
      c.first_asked_local = now;
    }
  std::uint32_t accepted = 0, active = 0;
  for (auto& [id, c] : p.cands) {
    if (c.state == CandState::Accepted) ++accepted, ++active;
    if (c.state == CandState::Asked && t - c.first_asked < answer_wait(p, id)) ++active;
  }
  // Ask more: preferred first, then the nearest free agents.
  std::vector<AgentId> fresh;
  if (active < p.want) {
    for (AgentId a : p.preferred)
      if (active + fresh.size() < p.want && a != self_ && !p.cands.count(a)) fresh.push_back(a);
    if (active + fresh.size() < p.want && !p.merge) {
      for (AgentId a : free_candidates(p, now)) {
        if (active + fresh.size() >= p.want) break;
        if (!contains(fresh, a)) fresh.push_back(a);
      }
    }
    for (AgentId a : fresh) {
      Cand c;
      c.first_asked = t;
      c.first_asked_local = now;
      p.cands[a] = c;
    }
    // Still short: ask again those that were only temporarily unavailable.
    for (auto& [id, c] : p.cands) {
      if (active + fresh.size() >= p.want) break;
      if (c.state != CandState::Refused || c.retry_at > now) continue;
      c.state = CandState::Asked;
      c.first_asked = t;
      c.first_asked_local = now;
      c.last_sent = -1e300;
      c.retry_at = 1e300;
      fresh.push_back(id);
    }
  }
  // (Re)send the request to everyone asked or accepted (keeps the reservations alive).
  std::vector<AgentId> to;
  for (auto& [id, c] : p.cands) {
    const bool ask = c.state == CandState::Asked || c.state == CandState::Accepted ||
                     (p.merge && c.state == CandState::Refused && contains(p.preferred, id));
    if (ask && now - c.last_sent >= cfg_.retransmit_s) {
      to.push_back(id);
      c.last_sent = now;
    }
  }
  if (!to.empty()) {
    auto r = make(GroupMsgKind::Request, to, now);
    r.time_s = p.prio_time;  // priority stamp (not a grant)
    r.request_id = p.request_id;
    r.group_id = p.group_id;
    r.n_min = p.n_min;
    r.epoch = group_ ? group_->view.epoch : 0;
    if (group_) r.members = group_->view.members;
    r.reason = p.reason;
    send(std::move(r));
  }
  // Decide.
  if (quiet(now)) return;
  const std::uint32_t have = accepted + (p.recruit ? static_cast<std::uint32_t>(counted_members(now).size()) : 1u);
  if (accepted >= p.want) {
    finish_pending_commit(now);
    return;
  }
  bool exhausted = free_candidates(p, now).empty() && now - p.started >= cfg_.give_up_s;
  for (AgentId a : p.preferred)
    if (!p.cands.count(a)) exhausted = false;
  for (auto& [id, c] : p.cands) {
    if (c.state == CandState::Asked &&
        (now - c.first_asked_local < cfg_.give_up_s || t - c.first_asked < answer_wait(p, id)))
      exhausted = false;
    if (c.state == CandState::Refused && c.retry_at < 1e299) exhausted = false;
  }
  if (p.merge) exhausted = false;
  if (exhausted || t >= p.deadline) {
    if (have >= cfg_.observable_min && (accepted > 0 || !p.recruit))
      finish_pending_commit(now);
    else
      finish_pending_refuse(now, (t >= p.deadline ? "timed out: " : "no more free agents: ") +
                                     std::to_string(accepted) + " of " + std::to_string(p.want) +
                                     " wanted agents accepted; " + std::to_string(have) + " < observable minimum " +
                                     std::to_string(cfg_.observable_min));
  }
}

void GroupMember::finish_pending_commit(double now) {
  Pending p = std::move(*pending_);
  pending_.reset();
  std::vector<AgentId> accepted, release;
  for (auto& [id, c] : p.cands) {
    if (c.state == CandState::Accepted)
      accepted.push_back(id);
    else if (c.state == CandState::Asked)
      release.push_back(id);
  }
  send_abort(release, p.request_id, p.group_id, "group complete", now);  // late acceptances
  if (!p.recruit) {
    Group g;
    g.request_id = p.request_id;
    g.view.group_id = p.group_id;
    g.view.epoch = 1;
    g.view.members = accepted;
    g.view.members.push_back(self_);
    std::sort(g.view.members.begin(), g.view.members.end());
    g.view.n_min = p.n_min;
    g.view.formed_time_s = now;
    g.view.formed_step = step_;
    for (AgentId a : accepted) {
      g.grant[a] = p.cands[a].grant_time;
      g.added[a] = now;
    }
    group_ = std::move(g);
    role_ = Role::Member;
    group_->was_leader = leader(now) == self_;
    std::string why = p.reason;
    const auto n = group_->view.members.size();
    if (n < p.n_min)
      why = "only " + std::to_string(n) + " of N_min " + std::to_string(p.n_min) + " agents available: group of " +
            std::to_string(n) + " (Alg. 4.4.4, N < N_min); " + why;
    auto c = make(GroupMsgKind::Commit, without(group_->view.members, self_), now);
    c.request_id = p.request_id;
    c.group_id = p.group_id;
    c.epoch = 1;
    c.members = group_->view.members;
    c.n_min = p.n_min;
    c.reason = why;
    send(std::move(c));
    group_->last_hb_sent = now;
    emit(GroupEvent::Kind::Committed, now, why, accepted, p.request_id);
    announce(now, n < p.n_min ? "formed_below_n_min" : "formed", why);
    return;
  }
  // Recruit / merge into our existing group.
  if (!group_) return;
  if (accepted.empty()) {
    after_shrink(now, "recruit ended without new members");
    return;
  }
  auto& g = *group_;
  for (AgentId a : accepted) {
    g.view.members.push_back(a);
    g.grant[a] = p.cands[a].grant_time;
    g.added[a] = now;
  }
  std::sort(g.view.members.begin(), g.view.members.end());
  g.view.members.erase(std::unique(g.view.members.begin(), g.view.members.end()), g.view.members.end());
  g.view.epoch += 1;
  if (p.merge) g.view.n_min = std::max<std::uint32_t>(g.view.n_min, g.view.members.size());
  auto c = make(GroupMsgKind::Commit, without(g.view.members, self_), now);
  c.request_id = p.request_id;
  c.group_id = g.view.group_id;
  c.epoch = g.view.epoch;
  c.members = g.view.members;
  c.n_min = g.view.n_min;
  c.reason = p.reason;
  send(std::move(c));
  g.last_hb_sent = now;
  emit(p.merge ? GroupEvent::Kind::Merged : GroupEvent::Kind::Recruited, now, p.reason, accepted, p.request_id);
  announce(now, p.merge ? "merged" : "recruited",
           (p.merge ? "absorbed " : "recruited ") + ids(accepted) + ": " + p.reason);
}

void GroupMember::finish_pending_refuse(double now, const std::string& why) {
  Pending p = std::move(*pending_);
  pending_.reset();
  release_open(p, why, now);
  if (!p.recruit) {
    role_ = Role::Free;
    GroupEvent e;
    e.kind = GroupEvent::Kind::Refused;
    e.group_id = p.group_id;
    e.request_id = p.request_id;
    e.n_min = p.n_min;
    e.time_s = now;
    e.reason = why;
    events_.push_back(std::move(e));
    return;
  }
  if (group_) after_shrink(now, "recruit failed: " + why);
}

// ---------------------------------------------------------------------------------------------
// member side

void GroupMember::send_heartbeat(double now, std::vector<AgentId> to) {
  if (!group_) return;
  auto h = make(GroupMsgKind::Heartbeat, std::move(to), now);
  h.request_id = group_->request_id;
  h.group_id = group_->view.group_id;
  h.epoch = group_->view.epoch;
  h.members = group_->view.members;
  h.n_min = group_->view.n_min;
  send(std::move(h));
}

void GroupMember::adopt_view(std::uint32_t epoch, std::vector<AgentId> members, std::uint32_t n_min, double now) {
  auto& g = *group_;
  for (AgentId a : members)
    if (a != self_ && !contains(g.view.members, a)) g.added[a] = now;
  for (AgentId a : g.view.members)
    if (!contains(members, a)) {
      g.grant.erase(a);
      g.added.erase(a);
    }
  g.view.epoch = epoch;
  g.view.members = std::move(members);
  g.view.n_min = n_min;
}

void GroupMember::handle_commit_or_heartbeat(const GroupMessage& m, double now) {
  std::vector<AgentId> members = m.members;
  std::sort(members.begin(), members.end());
  if (role_ == Role::Member && group_ && group_->view.group_id == m.group_id) {
    auto& g = *group_;
    if (contains(g.view.members, m.sender) || contains(members, m.sender)) {
      g.grant[m.sender] = std::max(g.grant[m.sender], m.time_s);
      if (cfg_.step_s > 0 && contains(g.view.members, m.sender)) g.added[m.sender] = now;  // (grant_valid)
    }
    if (better_view(m.epoch, members, g.view.epoch, g.view.members)) {
      if (!contains(members, self_)) {
        leave_group(now, GroupEvent::Kind::Removed,
                    "removed from group " + std::to_string(m.group_id) + " at epoch " + std::to_string(m.epoch) +
                        " (view " + ids(members) + ")");
        return;
      }
      const bool was = leader(now) == self_;
      adopt_view(m.epoch, std::move(members), m.n_min, now);
      if (was && leader(now) != self_) group_->was_leader = false;
    } else if (!contains(g.view.members, m.sender) && better_view(g.view.epoch, g.view.members, m.epoch, members)) {
      send_heartbeat(now, {m.sender});  // a removed member still talking: show it our view
    }
    return;
  }
  if (role_ == Role::Reserved && reservation_ && reservation_->group_id == m.group_id && contains(members, self_)) {
    if (reservation_->withdrawing) {  // we asked to be released: do not join
      release_reservation(now, true, "withdrew before the commit");
      auto l = make(GroupMsgKind::Leave, {m.sender}, now);
      l.request_id = m.request_id;
      l.group_id = m.group_id;
      l.epoch = m.epoch;
      l.reason = "withdrew (preempted)";
      send(std::move(l));
      return;
    }
    const Reservation res = *reservation_;
    reservation_.reset();
    Group g;
    g.request_id = res.request_id;
    g.view.group_id = m.group_id;
    g.view.epoch = m.epoch;
    g.view.members = members;
    g.view.n_min = m.n_min;
    g.view.formed_time_s = now;
    g.view.formed_step = m.step;
    for (AgentId a : members)
      if (a != self_) g.added[a] = now;
    g.grant[m.sender] = m.time_s;
    group_ = std::move(g);
    role_ = Role::Member;
    waiting_.reset();
    group_->was_leader = leader(now) == self_;
    send_heartbeat(now, without(group_->view.members, self_));
    group_->last_hb_sent = now;
    const bool recruit = res.group_id != res.request_id;
    emit(recruit ? GroupEvent::Kind::Joined : GroupEvent::Kind::Committed, now, m.reason, {self_}, res.request_id);
    return;
  }
  auto lg = left_groups_.find(m.group_id);
  if (lg != left_groups_.end() || contains(members, self_)) {
    // A group that still lists us although we are not (or no longer) in it.
    const bool dissolved = lg != left_groups_.end() && lg->second;
    auto r = make(dissolved ? GroupMsgKind::Dissolve : GroupMsgKind::Leave, {m.sender}, now);
    r.request_id = m.request_id;
    r.group_id = m.group_id;
    r.epoch = std::max<std::uint32_t>(m.epoch, 1);
    r.reason = dissolved ? "group was dissolved" : "not a member";
    send(std::move(r));
  }
}

void GroupMember::handle_leave(const GroupMessage& m, double now) {
  if (m.epoch == 0) {  // a candidate withdraws its acceptance of one of our requests
    if (pending_ && pending_->request_id == m.request_id) {
      // Released now; asked again later if still needed (the older request may not keep it).
      auto it = pending_->cands.find(m.sender);
      if (it != pending_->cands.end()) {
        it->second.state = CandState::Refused;
        it->second.reason = m.reason;
        it->second.retry_at = now + cfg_.candidate_timeout_s;
      }
    } else if (group_ && group_->view.group_id == m.group_id) {
      group_->grant.erase(m.sender);
      if (role_ == Role::Member && contains(group_->view.members, m.sender) && leader(now) == self_)
        remove_members({m.sender}, now, "member " + std::to_string(m.sender) + " withdrew");
    }
    send_abort({m.sender}, m.request_id, m.group_id, "released on withdrawal", now);
    if (pending_) drive_pending(now);
    return;
  }
  if (!group_ || role_ != Role::Member || group_->view.group_id != m.group_id) return;
  group_->grant.erase(m.sender);
  if (contains(group_->view.members, m.sender) && leader(now) == self_)
    remove_members({m.sender}, now,
                   "member " + std::to_string(m.sender) + " left" + (m.reason.empty() ? "" : ": " + m.reason));
}

void GroupMember::handle_dissolve(const GroupMessage& m, double now) {
  if (role_ == Role::Reserved && reservation_ && reservation_->group_id == m.group_id &&
      reservation_->requester == m.sender) {
    release_reservation(now, true, "group dissolved");
    return;
  }
  if (!group_ || role_ != Role::Member || group_->view.group_id != m.group_id) return;
  if (!contains(group_->view.members, m.sender)) return;
  leave_group(now, GroupEvent::Kind::Dissolved,
              "dissolved by " + std::to_string(m.sender) + (m.reason.empty() ? "" : ": " + m.reason));
  left_groups_[m.group_id] = true;
}

void GroupMember::remove_members(const std::vector<AgentId>& gone, double now, const std::string& why) {
  if (!group_) return;
  auto& g = *group_;
  std::vector<AgentId> removed;
  for (AgentId a : gone)
    if (a != self_ && contains(g.view.members, a)) removed.push_back(a);
  if (removed.empty()) return;
  for (AgentId a : removed) {
    g.view.members = without(g.view.members, a);
    g.grant.erase(a);
    g.added.erase(a);
  }
  g.view.epoch += 1;
  send_heartbeat(now, without(g.view.members, self_));
  g.last_hb_sent = now;
  emit(GroupEvent::Kind::MemberLost, now, why, removed);
  after_shrink(now, why);
}

// The group got smaller (or a recruit ended): recruit up to N_min, continue, or dissolve.
void GroupMember::after_shrink(double now, const std::string& why) {
  if (!group_) return;
  auto& g = *group_;
  const auto n = static_cast<std::uint32_t>(g.view.members.size());
  if (n >= g.view.n_min) {
    announce(now, "member_lost", why);
    return;
  }
  emit(GroupEvent::Kind::BelowMin, now, std::to_string(n) + " members < N_min " + std::to_string(g.view.n_min));
  if (!pending_) {
    Pending probe;
    const bool can_recruit = !free_candidates(probe, now).empty() && why.rfind("recruit", 0) != 0;
    if (can_recruit) {
      announce(now, "recruiting", why + "; recruiting " + std::to_string(g.view.n_min - n));
      start_recruit(g.view.n_min - n, now, "replace lost members", {}, false);
      return;
    }
  } else {
    pending_->want = std::max<std::uint32_t>(pending_->want, g.view.n_min - n);
    return;
  }
  if (n >= cfg_.observable_min) {
    announce(now, "continued",
             why + "; continuing with " + std::to_string(n) + " >= observable minimum " +
                 std::to_string(cfg_.observable_min));
    return;
  }
  const std::string r = why + "; " + std::to_string(n) + " < observable minimum " +
                        std::to_string(cfg_.observable_min) + ", nothing to recruit";
  dissolve(now, r);
}

void GroupMember::member_tick(double now) {
  auto& g = *group_;
  const double t = protocol_time(now);
  // Due when our clock has moved on by the interval, or (lock-step) the world's time by half a
  // lease: a stopped world moves no step, and a fast one runs many steps in one interval of our
  // clock, so the grant must stay fresh in both. Half a lease of step time keeps the stamp of the
  // last heartbeat before a stall within the lease; one per step (hundreds a second per member)
  // filled a reliable keep-all writer's history while a killed reader was not yet declared gone,
  // and the writes timed out (FaultRuns.LiveFaultCommands...).
  if (now - g.last_hb_sent >= cfg_.heartbeat_interval_s || t - last_grant_sent_ >= cfg_.lease_s / 2 - 1e-9) {
    send_heartbeat(now, without(g.view.members, self_));
    g.last_hb_sent = now;
  }
  const bool lead = leader(now) == self_;
  if (lead && !g.was_leader) {
    g.was_leader = true;
    emit(GroupEvent::Kind::EstimatorMoved, now, "lower-id members are no longer counted");
  } else if (!lead) {
    g.was_leader = false;
  }
  if (!lead) return;
  std::vector<AgentId> gone;
  for (AgentId a : g.view.members) {
    if (a == self_ || grant_valid(a, now)) continue;
    auto ad = g.added.find(a);
    const double since = ad == g.added.end() ? -1e300 : ad->second;
    auto gr = g.grant.find(a);
    const double heard = gr == g.grant.end() ? -1e300 : gr->second;
    // Lock-step: `since` is our clock's time of its latest grant (or of its joining our view).
    const bool expired = cfg_.step_s > 0 ? t >= heard + cfg_.lease_s && now >= since + cfg_.lease_s
                                         : now >= std::max(since, heard) + cfg_.lease_s;
    if (expired || peers_[a].lost) gone.push_back(a);
  }
  if (!gone.empty()) {
    const bool estimator_moved = std::any_of(gone.begin(), gone.end(), [&](AgentId a) { return a < self_; });
    remove_members(gone, now, "lease expired for " + ids(gone));
    if (group_ && estimator_moved) announce(now, "estimator_moved", "estimator is now " + std::to_string(self_));
  }
  if (!group_) return;
  if (merge_) {
    if (t - merge_->started > cfg_.merge_timeout_s) {
      merge_.reset();
    } else if (now - merge_->last_sent >= cfg_.retransmit_s) {
      send_merge(merge_->other_leader, merge_->reason, now);
      merge_->last_sent = now;
    }
  }
}

void GroupMember::leave_group(double now, GroupEvent::Kind why_kind, const std::string& why) {
  if (!group_) return;
  emit(why_kind, now, why, {self_});
  // The last member of a group leaving (e.g. removed after a pause): nobody else will announce
  // the group's end, so we do (otherwise observers see it live, with us in it, forever).
  if (why_kind != GroupEvent::Kind::Dissolved && group_->view.members == std::vector<AgentId>{self_})
    announce(now, "dissolved", why, true);
  if (pending_) {
    release_open(*pending_, "group left", now);
    pending_.reset();
  }
  left_groups_[group_->view.group_id] = why_kind == GroupEvent::Kind::Dissolved;
  while (left_groups_.size() > 32) left_groups_.erase(left_groups_.begin());
  group_.reset();
  merge_.reset();
  role_ = Role::Free;
  cool_down(now);
}

void GroupMember::dissolve(double now, std::string reason) {
  boot(now);
  check_silence(now);
  if (role_ == Role::Requesting && pending_ && !pending_->recruit) {
    finish_pending_refuse(now, "cancelled: " + reason);
    return;
  }
  if (role_ != Role::Member || !group_) return;
  auto d = make(GroupMsgKind::Dissolve, without(group_->view.members, self_), now);
  d.request_id = group_->request_id;
  d.group_id = group_->view.group_id;
  d.epoch = group_->view.epoch;
  d.members = group_->view.members;
  d.reason = reason;
  send(std::move(d));
  announce(now, "dissolved", reason, true);
  leave_group(now, GroupEvent::Kind::Dissolved, reason);
}

void GroupMember::leave(double now, std::string reason) {
  boot(now);
  check_silence(now);
  if (role_ != Role::Member || !group_) return;
  auto l = make(GroupMsgKind::Leave, without(group_->view.members, self_), now);
  l.request_id = group_->request_id;
  l.group_id = group_->view.group_id;
  l.epoch = std::max<std::uint32_t>(group_->view.epoch, 1);
  l.reason = reason;
  send(std::move(l));
  leave_group(now, GroupEvent::Kind::Removed, "left: " + reason);
}

void GroupMember::request_merge(msg::GroupId other_group, AgentId other_leader, double now, std::string reason) {
  boot(now);
  check_silence(now);
  if (role_ != Role::Member || !group_ || leader(now) != self_ || other_leader == self_ ||
      other_group == group_->view.group_id)
    return;
  merge_ = MergeProposal{other_group, other_leader, protocol_time(now), -1e300, std::move(reason)};
  member_tick(now);
}

// Merge: the group whose leader has the lower id survives and recruits the other's members; the
// other leader dissolves its group (its members wait out their grants, then accept the recruit).
void GroupMember::handle_merge(const GroupMessage& m, double now) {
  if (role_ != Role::Member || !group_ || m.group_id == group_->view.group_id) return;
  if (leader(now) != self_) return;
  if (m.members.empty()) return;
  std::vector<AgentId> theirs = m.members;
  std::sort(theirs.begin(), theirs.end());
  const std::string reason = m.reason.empty() ? "merge" : m.reason;
  if (self_ < m.sender) {  // we survive (the sender is the other group's leader)
    const bool running = pending_ && pending_->merge && pending_->preferred == theirs;
    if (!running) {
      emit(GroupEvent::Kind::Merged, now, "absorbing group " + std::to_string(m.group_id) + " " + ids(theirs), theirs);
      start_recruit(static_cast<std::uint32_t>(theirs.size()), now,
                    "merge with group " + std::to_string(m.group_id) + ": " + reason, theirs, true);
    }
    if (!group_) return;
    send_merge(m.sender, reason, now);
    merge_.reset();
    return;
  }
  // We are absorbed: tell the survivor our members, then dissolve.
  send_merge(m.sender, reason, now);
  emit(GroupEvent::Kind::Merged, now, "absorbed into group " + std::to_string(m.group_id), theirs);
  merge_.reset();
  dissolve(now, "merged into group " + std::to_string(m.group_id) + " (" + reason + ")");
}

// ---------------------------------------------------------------------------------------------
// timers

void GroupMember::tick(double now) {
  boot(now);
  check_silence(now);
  last_tick_ = now;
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
  if (pending_) drive_pending(now);
  if (role_ == Role::Member && group_) member_tick(now);
}

}  // namespace swarm::groups
