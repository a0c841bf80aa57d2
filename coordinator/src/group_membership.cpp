// GroupMember's member side: a committed group's heartbeats and views, members lost and
// recruited, leaving, dissolving and merging. docs/GROUP_FORMATION.md.
#include "swarm/groups/group_member.hpp"

#include <algorithm>
#include <utility>

#include "group_member_detail.hpp"

namespace swarm::groups {

using msg::AgentId;
using msg::GroupMessage;
using msg::GroupMsgKind;
using namespace detail;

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

void GroupMember::dissolve(double now, const std::string& reason) {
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

void GroupMember::leave(double now, const std::string& reason) {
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

}  // namespace swarm::groups
