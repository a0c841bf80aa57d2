// strategy.type track_bearing: bearings-only target tracking (Sec. 6.4, Alg. 6.4.1). Each reading
// carries a bearing of each target; every agent publishes its bearings of step k-1 as a
// measurement, waits for every live agent's, and steps the whole tracking::TrackTeam itself, so
// all agents hold the same groups, filters and merges. The groups are the group-formation
// service's: each group's lowest member asks for its pair at the first step; when Alg. 6.4.1's
// condition fails for a target's groups, their members wait while the leader of the lowest of
// them asks the service to merge the others into it, and every agent merges those groups in its
// team at the next step, once every member's pose shows the merged group (group g tracks target
// g mod targets). The lowest live member of each group publishes the group's estimate for the
// record; the agent moves to its formation slot.
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "strategy/strategy.hpp"
#include "swarm/tracking/team.hpp"

namespace swarm::agent::detail {
namespace {

// The service's group holds every one of `live` (and, a dead member's lease not yet expired,
// perhaps more).
bool committed_with(const Membership& m, const std::vector<msg::AgentId>& live) {
  return m.role == Membership::Role::Member &&
         std::includes(m.members.begin(), m.members.end(), live.begin(), live.end());
}

const AgentConfig& checked(const AgentConfig& cfg) {
  if (cfg.dims != 2) throw std::invalid_argument("bearings-only tracking runs in the plane (a 2D field)");
  if (cfg.tracking.team.agents != cfg.agent_count)
    throw std::invalid_argument("the tracking team's agents must be the swarm's agent_count");
  return cfg;
}

class TrackingStrategy final : public AgentStrategy {
 public:
  explicit TrackingStrategy(AgentCore& core)
      : AgentStrategy(core),
        team_(checked(core.cfg).tracking.team, core.cfg.tracking.starts) {  // checks the team's parameters
    core_.mode = msg::Mode::Tracking;
  }

  void on_reading(const msg::Reading& r) override {
    // One finite bearing per target, or the reading counts as lost.
    if (static_cast<int>(r.bearings.size()) != team_.params().targets) return;
    for (const double b : r.bearings)
      if (!std::isfinite(b)) return;
    if (auto* slot = own_bearings_.put(r.step)) *slot = r.bearings;
    core_.keep(Sample{r.step, r.position, r.bearings.front()});
  }
  bool step(msg::Step k, bool force, Progress& pr, Vec3& move) override;
  // The service's group (the shells stamp the same on the wire).
  msg::GroupId pose_group() const override {
    return core_.membership.role == Membership::Role::Member ? core_.membership.group_id : 0;
  }

 private:
  bool group_committed(bool force, Progress& pr);                           // false while waiting
  bool merge_committed(int target, msg::Step k, bool force, Progress& pr);  // false while waiting
  bool merge_visible(int target, msg::Step k) const;
  std::vector<int> members_of_target(int target) const;

  tracking::TrackTeam team_;
  std::vector<tracking::TeamBearing> team_bearings_;                     // scratch of the step
  std::vector<const msg::Measurement*> team_have_;                       // per agent, its measurement of k-1
  StepWindow<std::vector<double>, AgentCore::kKeepSteps> own_bearings_;  // own bearings by pose step
  // Targets whose groups' Alg. 6.4.1 condition failed (-> the step of the bearings it failed on);
  // the team merges them once every member's pose shows the service's merged group.
  std::map<int, msg::Step> merge_due_;
  std::map<msg::GroupId, msg::Step> merge_asked_;  // (survivor's leader) groups asked to merge, when
  bool asked_ = false;                             // the pair's help request went to the group-formation service
  std::uint64_t refused_at_ask_ = 0;
};

bool TrackingStrategy::group_committed(bool force, Progress& pr) {
  // Alg. 6.4.1 starts with pairs: the group-formation service commits each one, its lowest live
  // member asking for the others (its preferred candidates, so that the pair is the scenario's).
  const msg::AgentId self = core_.cfg.id;
  const Membership& ms = core_.membership;
  const std::vector<msg::AgentId> live = core_.live_members(team_.group_of(static_cast<int>(self)).members);
  if (live.size() < 2 || committed_with(ms, live)) return true;
  if (live.front() == self && ms.role == Membership::Role::Free && (!asked_ || ms.refused > refused_at_ask_)) {
    HelpRequest h;
    h.n_min = static_cast<std::uint32_t>(live.size());
    h.reason = "Alg. 6.4.1: a tracking group of " + std::to_string(live.size());
    for (const msg::AgentId a : live)
      if (a != self) h.candidates.push_back(a);
    pr.out.help = std::move(h);
    asked_ = true;
    refused_at_ask_ = ms.refused;
  }
  if (force) return true;  // the team's groups stand without the service's commit
  core_.describe_wait(pr, [&] {
    std::string who;
    for (const msg::AgentId a : live) who += (who.empty() ? "" : ", ") + std::to_string(a);
    return "the group-formation service to commit the tracking group {" + who + "}";
  });
  return false;
}

std::vector<int> TrackingStrategy::members_of_target(int target) const {
  std::vector<int> out;
  for (const auto& g : team_.groups())
    if (g.target == target) out.insert(out.end(), g.members.begin(), g.members.end());
  return out;
}

bool TrackingStrategy::merge_committed(int target, msg::Step k, bool force, Progress& pr) {
  // Alg. 6.4.1 S7 through the group-formation service: the leader of the target's group with the
  // lowest members proposes a merge to each other group's leader of that target in turn (the
  // protocol's merge keeps the group whose leader has the lower id and recruits the other's
  // members). Its members wait until the service's group holds all of them.
  const Membership& ms = core_.membership;
  const std::vector<msg::AgentId> live = core_.live_members(members_of_target(target));
  if (committed_with(ms, live)) return true;
  if (!live.empty() && live.front() == core_.cfg.id && ms.role == Membership::Role::Member) {
    for (const auto& g : team_.groups()) {
      if (g.target != target) continue;
      const std::vector<msg::AgentId> theirs = core_.live_members(g.members);
      if (theirs.empty() || committed_with(ms, theirs)) continue;  // ours, or absorbed already
      const msg::Pose* pose = core_.peer_pose_at(theirs.front(), k - 1);
      const msg::GroupId gid = pose ? pose->group_id : 0;
      if (gid == 0) break;  // not in a group (yet): nothing to merge with this step
      const auto asked = merge_asked_.find(gid);
      if (asked == merge_asked_.end() || k >= asked->second + 10) {  // again after 10 steps
        pr.out.merge = MergeRequest{gid, theirs.front(),
                                    "Alg. 6.4.1: the merge condition failed at step " + std::to_string(k - 1)};
        merge_asked_[gid] = k;
      }
      break;  // one group at a time (the protocol runs one merge proposal)
    }
  }
  if (force) return false;  // the team merges at a later step, once the service has
  core_.describe_wait(pr, [&] {
    return "the group-formation service to merge the groups of target " + std::to_string(target) + " (Alg. 6.4.1)";
  });
  return false;
}

bool TrackingStrategy::merge_visible(int target, msg::Step k) const {
  // Every agent decides from the same data, the poses of step k-1 (the gate has them all): the
  // service has merged the target's groups when all their live members were in one group.
  const std::vector<msg::AgentId> live = core_.live_members(members_of_target(target));
  msg::GroupId common = 0;
  for (const msg::AgentId a : live) {
    const msg::Pose* p = a == core_.cfg.id ? &core_.pose : core_.peer_pose_at(a, k - 1);
    const msg::GroupId gid = p ? p->group_id : 0;
    if (gid == 0 || (common != 0 && gid != common)) return false;
    common = gid;
  }
  return live.size() >= 2;
}

bool TrackingStrategy::step(msg::Step k, bool force, Progress& pr, Vec3& move) {
  const int self = static_cast<int>(core_.cfg.id);
  if (core_.phase == Phase::Gated) {  // A: our bearings of step k-1, for every agent's team
    core_.share_own_reading(k, team_.group_of(self).id, own_bearings_.find(k - 1), pr);
    core_.phase = Phase::Measured;
  }
  if (core_.phase == Phase::Measured) {  // B: every live agent's bearings of k-1; the team's step
    if (!core_.team_measurements(k, force, pr, team_have_)) return false;
    // The merges the service committed during the last step (S7), before this step's update.
    for (auto it = merge_due_.begin(); it != merge_due_.end();) {
      if (!merge_visible(it->first, k)) {
        ++it;
        continue;
      }
      const std::uint32_t before = team_.group_of(self).id;
      const tracking::TeamGroup& g = team_.merge(it->first);
      core_.event(pr, "groups_merged",
                  nlohmann::json{{"agent", core_.cfg.id},
                                 {"step", it->second},
                                 {"merged_before_step", k - 1},
                                 {"target", g.target},
                                 {"group", g.id},
                                 {"previous_group", before},
                                 {"members", g.members},
                                 {"service_group", core_.pose.group_id}}
                      .dump());
      it = merge_due_.erase(it);
      merge_asked_.clear();
    }
    if (!group_committed(force, pr)) return false;
    team_bearings_.clear();
    const auto targets = static_cast<std::size_t>(team_.params().targets);
    for (std::size_t a = 0; a < team_have_.size(); ++a)  // in id order: every agent steps the same team
      if (const msg::Measurement* m = team_have_[a]; m && m->bearings.size() == targets)
        for (std::size_t j = 0; j < targets; ++j)
          if (std::isfinite(m->bearings[j]))
            team_bearings_.push_back({static_cast<int>(a), m->position.head<2>(), m->bearings[j], static_cast<int>(j)});
    if (team_.step(team_bearings_))
      for (const int t : team_.due()) merge_due_.emplace(t, k - 1);
    core_.phase = Phase::Merging;
  }
  if (core_.phase == Phase::Merging) {  // B': our group's merge (S7): wait until the service has committed it
    const int mine = team_.group_of(self).target;
    if (const auto due = merge_due_.find(mine);
        due != merge_due_.end() && !merge_committed(mine, k, force, pr) && !force)
      return false;
    // The lowest live member publishes its group's estimate of step k-1 (the record of the run).
    const tracking::TeamGroup& g = team_.group_of(self);
    if (core_.lowest_live(g.members) == self && g.initialised) {
      msg::GroupEstimate e;
      e.group_id = g.id;
      e.step = k - 1;
      e.estimator_id = core_.cfg.id;
      e.center = Vec3(g.centre.x(), g.centre.y(), 0.0);
      e.value = g.cost;  // eq. (117)
      const tracking::Vec4& st = g.ekf.state();
      const tracking::Mat4& cov = g.ekf.covariance();
      e.state.assign(st.data(), st.data() + 4);
      e.covariance.assign(cov.data(), cov.data() + 16);
      e.filter = "ekf";
      for (std::size_t j = 0; j < g.members.size() && j < g.slots.size(); ++j)
        e.targets.push_back(
            msg::FormationTarget{static_cast<msg::AgentId>(g.members[j]), Vec3(g.slots[j].x(), g.slots[j].y(), 0.0)});
      pr.out.estimates.push_back(std::move(e));
    }
    core_.phase = Phase::Estimated;
  }
  // C: to our slot of the formation (the core's motion limit keeps it within max_step).
  move = Vec3::Zero();
  if (const auto slot = team_.slot_of(self)) move.head<2>() = *slot - core_.pose.position.head<2>();
  return true;
}

}  // namespace

std::unique_ptr<AgentStrategy> make_tracking(AgentCore& core) { return std::make_unique<TrackingStrategy>(core); }

}  // namespace swarm::agent::detail
