#include "strategy/core.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::agent::detail {

const msg::Measurement* of_agent(const std::vector<msg::Measurement>& ms, msg::AgentId a) {
  for (const auto& m : ms)
    if (m.agent_id == a) return &m;
  return nullptr;
}

namespace {
void set_of_agent(std::vector<msg::Measurement>& ms, const msg::Measurement& m) {
  for (auto& x : ms)
    if (x.agent_id == m.agent_id) {
      x = m;
      return;
    }
  ms.push_back(m);
}
}  // namespace

AgentCore::AgentCore(const AgentConfig& c) : cfg(c) {
  pose.agent_id = c.id;
  pose.incarnation = c.incarnation;
  pose.step = 0;
  pose.position = c.start;
  if (c.dims == 2) pose.position.z() = 0.0;
}

// ---- motion ----

Vec3 AgentCore::limit_motion(const Vec3& move) const {
  Vec3 m = move;
  if (cfg.dims == 2) m.z() = 0.0;
  const double len = m.norm();
  if (len > cfg.max_step) m *= cfg.max_step / len;
  if (cfg.motion == Motion::Unicycle && m.norm() > 0.0 && cfg.max_turn_rate > 0.0) {
    // Unicycle: the heading turns by at most max_turn_rate per step; the agent moves along it.
    const double want = std::atan2(m.y(), m.x());
    double turn = std::remainder(want - pose.heading, 2.0 * M_PI);
    turn = std::clamp(turn, -cfg.max_turn_rate, cfg.max_turn_rate);
    const double heading = pose.heading + turn;
    const double len2 = m.head<2>().norm() * std::max(0.0, std::cos(want - heading));
    m.x() = len2 * std::cos(heading);
    m.y() = len2 * std::sin(heading);
  }
  return m;
}

void AgentCore::finish_step(msg::Step k, double time_s, const Vec3& move, msg::GroupId group, Progress& pr) {
  // A strategy that places the agent (surface: no max_step, Sec. 7.2.2 assumes the formation
  // control achieved) sets place_at; every other moves by at most max_step.
  const Vec3 m = place_at ? Vec3(*place_at - pose.position) : limit_motion(move);
  if (place_at) {
    pose.position = *place_at;
    place_at.reset();
  } else {
    pose.position += m;
  }
  pose.step = k;
  pose.time_s = time_s;
  pose.velocity = m / cfg.dt;
  if (m.head<2>().norm() > 0.0) pose.heading = std::atan2(m.y(), m.x());
  pose.mode = mode;
  pose.group_id = group;
  for (auto& x : pending) pr.out.measurements.push_back(std::move(x));
  pending.clear();
  phase = Phase::Done;
  pr.done = true;
  pr.out.pose = pose;
}

// ---- own readings ----

void AgentCore::keep(const Sample& s) {
  history.push_back(s);
  while (history.size() > 3) history.pop_front();
  if (Sample* slot = own_by_step.put(s.step)) *slot = s;
}

void AgentCore::queue_measurement(const msg::Reading& r) {
  msg::Measurement m;
  m.agent_id = cfg.id;
  m.step = r.step;
  m.position = r.position;
  m.value = r.value;
  m.group_id = pose.group_id;
  pending.push_back(std::move(m));
}

// ---- peers ----

const msg::Pose* AgentCore::peer_pose_at(msg::AgentId id, msg::Step s) const {
  const auto it = peers.find(id);
  if (it == peers.end()) return nullptr;
  const auto* e = it->second.at_or_before(s);
  return e ? &e->value : nullptr;
}

void AgentCore::put_measurement(const msg::Measurement& m) {
  bool fresh = false;
  if (StepMeasurements* slot = measurements.put(m.step, &fresh)) {
    if (fresh) slot->clear();
    set_of_agent(*slot, m);
  }
}

void AgentCore::resolve_request(const msg::SwitchRequest& s) {
  if (s.from == msg::Mode::Requesting) {
    resolved.insert({s.agent_id, s.step});
    while (resolved.size() > 64) resolved.erase(resolved.begin());
  }
}

bool AgentCore::team_member_live(msg::AgentId a) const {
  // A peer not seen yet is waited for too (its pose can reach us after the world's clock; the
  // shell waits for every peer's writers before the first pose, so only a peer that never
  // started stays unseen: the shell forces that step, and team_measurements then counts the
  // peer as gone). Leaving a peer out of a step would give this agent a team unlike the others'.
  if (a == cfg.id || live_peers.count(a)) return true;
  return !gone_peers.count(a);
}

int AgentCore::lowest_live(const std::vector<int>& members) const {
  for (const int a : members)
    if (team_member_live(static_cast<msg::AgentId>(a))) return a;
  return -1;
}

std::vector<msg::AgentId> AgentCore::live_members(const std::vector<int>& members) const {
  std::vector<msg::AgentId> live;
  for (const int a : members)
    if (team_member_live(static_cast<msg::AgentId>(a))) live.push_back(static_cast<msg::AgentId>(a));
  std::sort(live.begin(), live.end());
  return live;
}

// ---- the step ----

bool AgentCore::gate(msg::Step k, bool asked_at_k_minus_1, Progress& pr) const {
  // Lock-step: the data of step k-1 that this step may use must all be in (ARCHITECTURE.md,
  // "Strategies"): every live peer's pose k-1, and the outcome of every request made at k-1.
  for (const msg::AgentId p : live_peers) {
    const msg::Pose* q = peer_pose_at(p, k - 1);
    const auto it = peers.find(p);
    if (it == peers.end() || it->second.empty() || it->second.newest()->step + 1 < k) {
      describe_wait(pr, [&] { return "the pose of step " + std::to_string(k - 1) + " of agent " + std::to_string(p); });
      return false;
    }
    if (q && q->step == k - 1 && q->mode == msg::Mode::Requesting) {
      if (asked_at_k_minus_1 && p > cfg.id) continue;  // the lower id goes first; p will give way
      if (!resolved.count({p, k - 1})) {
        describe_wait(pr, [&] {
          return "the outcome of agent " + std::to_string(p) + "'s request for help at step " + std::to_string(k - 1);
        });
        return false;
      }
    }
  }
  if (membership.role == Membership::Role::Reserved) {
    describe_wait(pr, [] { return std::string("the group request this agent accepted (Commit or Abort)"); });
    return false;
  }
  return true;
}

void AgentCore::event(Progress& pr, const std::string& kind, const std::string& detail) const {
  msg::Event e;
  e.source_id = cfg.id + 1;
  e.step = step;
  e.component = "agent";
  e.kind = kind;
  e.detail = detail;
  pr.out.events.push_back(std::move(e));
}

void AgentCore::share_own_reading(msg::Step k, msg::GroupId gid, const std::vector<double>* bearings, Progress& pr) {
  msg::Measurement m;
  m.agent_id = cfg.id;
  m.step = k - 1;
  m.group_id = gid;
  if (const Sample* own = own_by_step.find(k - 1)) {
    m.position = own->position;
    m.value = own->value;
    if (bearings) m.bearings = *bearings;
  } else {
    m.position = pose.position;
    m.missing = true;
  }
  put_measurement(m);
  pr.out.measurements.push_back(std::move(m));
}

bool AgentCore::team_measurements(msg::Step k, bool force, Progress& pr, std::vector<const msg::Measurement*>& have) {
  static const StepMeasurements kNone;
  const StepMeasurements* step_ms = measurements.find(k - 1);
  const StepMeasurements& all = step_ms ? *step_ms : kNone;
  have.assign(static_cast<std::size_t>(cfg.agent_count), nullptr);
  for (msg::AgentId a = 0; a < static_cast<msg::AgentId>(cfg.agent_count); ++a) {
    const msg::Measurement* m = of_agent(all, a);
    if (!m && team_member_live(a)) {
      if (!force) {
        describe_wait(
            pr, [&] { return "the measurement of step " + std::to_string(k - 1) + " of agent " + std::to_string(a); });
        return false;
      }
      if (a != cfg.id && !peers.count(a)) gone_peers.insert(a);  // never seen, even when a step had to be forced
    }
    if (m && !m->missing) have[a] = m;
  }
  return true;
}

}  // namespace swarm::agent::detail
