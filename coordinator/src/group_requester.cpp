// GroupMember's requester side: our own request for help, or (leader) a recruit or merge for
// our group: picking and asking candidates, collecting answers, committing or refusing.
// docs/GROUP_FORMATION.md.
#include "swarm/groups/group_member.hpp"

#include <algorithm>
#include <utility>

#include "group_member_detail.hpp"

namespace swarm::groups {

using msg::AgentId;
using msg::GroupMessage;
using msg::GroupMsgKind;
using namespace detail;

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
  if (active < p.want) ask_more(p, active, now);
  send_request(p, now);
  decide_pending(accepted, now);
}

// Ask more: preferred first, then the nearest free agents.
void GroupMember::ask_more(Pending& p, std::uint32_t active, double now) {
  const double t = protocol_time(now);
  std::vector<AgentId> fresh;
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
void GroupMember::send_request(Pending& p, double now) {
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
}

// Commit, refuse, or wait for more answers.
void GroupMember::decide_pending(std::uint32_t accepted, double now) {
  const Pending& p = *pending_;
  const double t = protocol_time(now);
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

}  // namespace swarm::groups
