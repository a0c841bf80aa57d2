#include "swarm/agent/agent.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace swarm::agent {
namespace {
constexpr std::uint64_t kPerturbationStream = 0xA6E47;

const msg::Measurement* of_agent(const std::vector<msg::Measurement>& ms, msg::AgentId a) {
  for (const auto& m : ms)
    if (m.agent_id == a) return &m;
  return nullptr;
}
void set_of_agent(std::vector<msg::Measurement>& ms, const msg::Measurement& m) {
  for (auto& x : ms)
    if (x.agent_id == m.agent_id) {
      x = m;
      return;
    }
  ms.push_back(m);
}
}  // namespace

const char* to_string(Strategy s) {
  switch (s) {
    case Strategy::Gradient: return "gradient";
    case Strategy::Switching: return "switching";
    case Strategy::Cooperative: return "cooperative";
    case Strategy::Fish: return "fish";
    case Strategy::Tracking: return "tracking";
    case Strategy::Surface: return "surface";
  }
  return "?";
}

std::optional<Vec3> gradient_from_three(const Vec3& r0, double y0, const Vec3& r1, double y1,
                                        const Vec3& r2, double y2, double singular_tol) {
  // eq. (50)-(51): [r0 - r1; r1 - r2] g = [y0 - y1; y1 - y2]. In 3D the two moves span a plane;
  // we solve in that plane (minimum-norm solution), which is what two readings can tell.
  const Vec3 d1 = r0 - r1;
  const Vec3 d2 = r1 - r2;
  const double n1 = d1.norm(), n2 = d2.norm();
  if (n1 == 0.0 || n2 == 0.0) return std::nullopt;
  const double cross = d1.cross(d2).norm();  // |det R| in 2D
  if (cross < singular_tol * n1 * n2) return std::nullopt;
  Eigen::Matrix<double, 2, 3> R;
  R.row(0) = d1.transpose();
  R.row(1) = d2.transpose();
  const Eigen::Vector2d dy(y0 - y1, y1 - y2);
  // g = R^T (R R^T)^-1 dy; R R^T is 2x2 SPD when the moves are not parallel.
  const Eigen::Matrix2d RRt = R * R.transpose();
  const Eigen::Vector2d lambda = RRt.ldlt().solve(dy);
  return Vec3(R.transpose() * lambda);
}

Vec3 gradient_along_move(const Vec3& r0, double y0, const Vec3& r1, double y1) {
  const Vec3 d = r0 - r1;
  const double n2 = d.squaredNorm();
  if (n2 == 0.0) return Vec3::Zero();
  return (y0 - y1) / n2 * d;  // eq. (52), first term
}

AgentLogic::AgentLogic(const AgentConfig& cfg)
    : cfg_(cfg), rng_(derive_seed(cfg.seed, {cfg.id, cfg.incarnation, kPerturbationStream})) {
  if (cfg.dims != 2 && cfg.dims != 3) throw std::invalid_argument("AgentConfig.dims must be 2 or 3");
  if (!(cfg.max_step > 0.0)) throw std::invalid_argument("AgentConfig.max_step must be > 0");
  if (!(cfg.gradient.step > 0.0)) throw std::invalid_argument("gradient step (delta_1) must be > 0");
  if (!(cfg.dt > 0.0)) throw std::invalid_argument("AgentConfig.dt must be > 0");
  if (cfg.agent_count < 1) throw std::invalid_argument("AgentConfig.agent_count must be >= 1");
  if (cfg.strategy == Strategy::Switching || cfg.strategy == Strategy::Cooperative) {
    if (cfg.dims != 2) throw std::invalid_argument("the cooperative strategies run on 2D fields");
    if (cfg.switching.request_delay < 0) throw std::invalid_argument("request_delay must be >= 0");
    raz_.emplace(cfg.switching.razumikhin);
  }
  if (cfg.strategy == Strategy::Fish) {
    if (cfg.dims != 2) throw std::invalid_argument("fish-school seeking runs on 2D fields");
    fish_.emplace(cfg.fish, static_cast<int>(cfg.id), cfg.agent_count);
    mode_ = msg::Mode::GradientFree;
  }
  if (cfg.strategy == Strategy::Surface) {
    if (cfg.dims != 3) throw std::invalid_argument("level-surface curve tracking runs on a 3D field");
    surface_.emplace(cfg.surface.spec, cfg.agent_count, cfg.surface.centre, cfg.surface.noise);  // checks the layout
    mode_ = msg::Mode::LevelSurface;
  }
  if (cfg.strategy == Strategy::Tracking) {
    if (cfg.dims != 2) throw std::invalid_argument("bearings-only tracking runs in the plane (a 2D field)");
    if (cfg.tracking.team.agents != cfg.agent_count)
      throw std::invalid_argument("the tracking team's agents must be the swarm's agent_count");
    team_.emplace(cfg.tracking.team, cfg.tracking.starts);  // checks the team's parameters
    mode_ = msg::Mode::Tracking;
  }
  pose_.agent_id = cfg.id;
  pose_.incarnation = cfg.incarnation;
  pose_.step = 0;
  pose_.position = cfg.start;
  if (cfg.dims == 2) pose_.position.z() = 0.0;
  // Cooperative from the start: agent 0 asks everyone at step 0 (its pose says so), and the
  // group cooperates from step 1 (Sec. 6.3's cooperative runs).
  if (cfg.strategy == Strategy::Cooperative && cfg.id == 0 && cfg.incarnation == 0) {
    mode_ = msg::Mode::Requesting;
    request_step_ = 0;
  }
  pose_.mode = mode_;
}

msg::Pose AgentLogic::initial_pose(double time_s) const {
  msg::Pose p = pose_;
  p.step = 0;
  p.time_s = time_s;
  return p;
}

// ---- inputs ----

void AgentLogic::on_reading(const msg::Reading& r) {
  if (r.agent_id != cfg_.id || r.incarnation != cfg_.incarnation || r.dropped) return;
  if (!std::isfinite(r.value)) return;
  if (!history_.empty() && r.step <= history_.back().step) return;  // stale or duplicate
  if (team_ || surface_) {  // the team strategies share their reading in the step (A); tracking's is the bearing
    if (team_) {  // one finite bearing per target, or the reading counts as lost
      if (static_cast<int>(r.bearings.size()) != team_->params().targets) return;
      for (const double b : r.bearings)
        if (!std::isfinite(b)) return;
      if (auto* slot = own_bearings_.put(r.step)) *slot = r.bearings;
    }
    const Sample s{r.step, r.position, team_ ? r.bearings.front() : r.value};
    history_.push_back(s);
    while (history_.size() > 3) history_.pop_front();
    if (Sample* slot = own_by_step_.put(r.step)) *slot = s;
    return;
  }
  const Sample s{r.step, r.position, r.value};
  history_.push_back(s);
  while (history_.size() > 3) history_.pop_front();
  if (Sample* slot = own_by_step_.put(r.step)) *slot = s;
  fresh_.push_back(s);
  if (mode_ == msg::Mode::Individual || mode_ == msg::Mode::Requesting) path_.push_back(s);
  msg::Measurement m;
  m.agent_id = cfg_.id;
  m.step = r.step;
  m.position = r.position;
  m.value = r.value;
  m.group_id = pose_.group_id;
  pending_.push_back(std::move(m));
}

void AgentLogic::on_peer_pose(const msg::Pose& p) {
  if (p.agent_id == cfg_.id) return;
  auto& m = peers_[p.agent_id];
  if (!m.empty() && p.incarnation < m.newest()->value.incarnation) return;  // an older life
  if (msg::Pose* slot = m.put(p.step)) *slot = p;
}

void AgentLogic::on_peer_measurement(const msg::Measurement& m) {
  // Kept whatever our group: a member's measurement can arrive before we learn we are a member.
  if (m.group_id == 0) return;
  if (!measurements_.empty() && m.step + kKeepSteps < measurements_.newest()->step) return;
  bool fresh = false;
  if (StepMeasurements* slot = measurements_.put(m.step, &fresh)) {
    if (fresh) slot->clear();
    set_of_agent(*slot, m);
  }
}

void AgentLogic::on_group_estimate(const msg::GroupEstimate& e) {
  auto& g = estimates_[e.group_id];
  if (msg::GroupEstimate* slot = g.put(e.step)) *slot = e;
  // At most a few other groups' estimates (a group we may be about to join).
  for (auto it = estimates_.begin(); estimates_.size() > 4 && it != estimates_.end();)
    it = (group_ && it->first == group_->group_id) || it->first == e.group_id ? std::next(it) : estimates_.erase(it);
}

void AgentLogic::on_switch(const msg::SwitchRequest& s) {
  if (s.from == msg::Mode::Requesting) {
    resolved_.insert({s.agent_id, s.step});
    while (resolved_.size() > 64) resolved_.erase(resolved_.begin());
  }
}

void AgentLogic::on_membership(const Membership& m) {
  membership_ = m;
  if (left_group_ && !left(m)) left_group_.reset();
}

void AgentLogic::set_live_peers(std::set<msg::AgentId> peers) {
  for (const msg::AgentId p : live_peers_)
    if (!peers.count(p)) gone_peers_.insert(p);
  for (const msg::AgentId p : peers) gone_peers_.erase(p);
  live_peers_ = std::move(peers);
}

// ---- helpers ----

const msg::Pose* AgentLogic::peer_pose_at(msg::AgentId id, msg::Step s) const {
  const auto it = peers_.find(id);
  if (it == peers_.end()) return nullptr;
  const auto* e = it->second.at_or_before(s);
  return e ? &e->value : nullptr;
}

bool AgentLogic::left(const Membership& m) const {
  return left_group_ && m.role == Membership::Role::Member && m.group_id == *left_group_;
}

bool AgentLogic::gate(msg::Step k, Progress& pr) const {
  // Lock-step: the data of step k-1 that this step may use must all be in (ARCHITECTURE.md,
  // "Strategies"): every live peer's pose k-1, and the outcome of every request made at k-1.
  for (const msg::AgentId p : live_peers_) {
    const msg::Pose* q = peer_pose_at(p, k - 1);
    const auto it = peers_.find(p);
    if (it == peers_.end() || it->second.empty() || it->second.newest()->step + 1 < k) {
      describe_wait(pr, [&] { return "the pose of step " + std::to_string(k - 1) + " of agent " + std::to_string(p); });
      return false;
    }
    if (q && q->step == k - 1 && q->mode == msg::Mode::Requesting) {
      const bool i_asked_too = mode_ == msg::Mode::Requesting && request_step_ == k - 1;
      if (i_asked_too && p > cfg_.id) continue;  // the lower id goes first; p will give way
      if (!resolved_.count({p, k - 1})) {
        describe_wait(pr, [&] { return "the outcome of agent " + std::to_string(p) + "'s request for help at step " + std::to_string(k - 1); });
        return false;
      }
    }
  }
  if (membership_.role == Membership::Role::Reserved) {
    describe_wait(pr, [] { return std::string("the group request this agent accepted (Commit or Abort)"); });
    return false;
  }
  return true;
}

void AgentLogic::event(Progress& pr, const std::string& kind, const std::string& detail) {
  msg::Event e;
  e.source_id = cfg_.id + 1;
  e.step = step_;
  e.component = "agent";
  e.kind = kind;
  e.detail = detail;
  pr.out.events.push_back(std::move(e));
}

void AgentLogic::emit_switch(Progress& pr, msg::Step s, msg::Mode from, msg::Mode to, const std::string& reason) {
  msg::SwitchRequest sw;
  sw.agent_id = cfg_.id;
  sw.step = s;
  sw.from = from;
  sw.to = to;
  sw.n_min = last_n_min_;
  sw.position = pose_.position;
  sw.reason = reason;
  if (from == msg::Mode::Requesting) on_switch(sw);
  pr.out.switches.push_back(std::move(sw));
}

HelpRequest AgentLogic::size_request() {
  HelpRequest h;
  const auto all = static_cast<std::uint32_t>(cfg_.agent_count);
  if (cfg_.strategy == Strategy::Cooperative || cfg_.switching.nmin_all) {
    h.n_min = all;
    h.reason = "every agent joins (n_min: all)";
    return h;
  }
  // Alg. 6.3.1 S.4: N_min from this agent's own readings along its path.
  VecX ys(static_cast<Eigen::Index>(path_.size()));
  MatX path(2, static_cast<Eigen::Index>(path_.size()));
  for (std::size_t j = 0; j < path_.size(); ++j) {
    ys[static_cast<Eigen::Index>(j)] = path_[j].value;
    path.col(static_cast<Eigen::Index>(j)) = path_[j].position.head<2>();
  }
  // The free peers where they were at step k-1 (not the latest poses: those depend on timing).
  std::vector<Vec2> pos{pose_.position.head<2>()};
  std::vector<msg::AgentId> ids{cfg_.id};
  for (const auto& [id, poses] : peers_)
    if (const msg::Pose* q = peer_pose_at(id, step_ - 1); q && q->group_id == 0 && (q->mode == msg::Mode::Individual || q->mode == msg::Mode::Starting)) {
      pos.push_back(q->position.head<2>());
      ids.push_back(id);
    }
  MatX all_pos(2, static_cast<Eigen::Index>(pos.size()));
  for (std::size_t j = 0; j < pos.size(); ++j) all_pos.col(static_cast<Eigen::Index>(j)) = pos[j];
  const strategies::GroupChoice c = strategies::choose_group(ys, path, all_pos, 0, cfg_.switching.sizing);
  for (std::size_t j = 1; j < c.members.size(); ++j) h.candidates.push_back(ids[static_cast<std::size_t>(c.members[j])]);
  if (c.feasible) {
    h.n_min = static_cast<std::uint32_t>(c.n_min);
    char why[160];
    std::snprintf(why, sizeof why, "N_min %d (N > %.4f; sigma %.1f, |dz| %.1f; ", c.n_min, c.bound,
                  std::sqrt(c.noise_variance), c.delta_z);
    h.reason = why + c.estimators + ")";
    // Alg. 4.4.4: with fewer agents than N_min, all of them form the group. The request never
    // asks for more agents than the swarm has (the wire refuses such a request or switch).
    if (h.n_min > all) {
      h.n_min = all;
      h.reason += ": more than the " + std::to_string(all) + " agents, every agent joins";
    }
  } else {
    h.n_min = all;
    h.reason = "N_min not feasible (" + c.why + "): every agent joins";
  }
  return h;
}

void AgentLogic::become_individual() {
  if (group_ && membership_.role == Membership::Role::Member && membership_.group_id == group_->group_id)
    left_group_ = group_->group_id;
  mode_ = msg::Mode::Individual;
  group_.reset();
  estimator_.reset();
  snr_.reset();
  snr_back_ = false;
  history_.clear();
  fresh_.clear();
  if (raz_) raz_->reset();
  measurements_.clear();
  estimates_.clear();
}

void AgentLogic::start_cooperation(msg::Step k, Progress& pr) {
  mode_ = msg::Mode::Cooperative;
  snr_.emplace(cfg_.switching.snr);
  snr_step_ = ~msg::Step{0};
  snr_->start(k - 1);  // T_s: the step of the first cooperative measurement
  snr_back_ = false;
  fresh_.clear();
  emit_switch(pr, k, msg::Mode::Individual, msg::Mode::Cooperative,
              "group " + std::to_string(group_->group_id) + " of " + std::to_string(group_->members.size()) +
                  " (n_min " + std::to_string(group_->n_min) + ")");
}

void AgentLogic::adopt_estimator(msg::Step k, Progress& pr) {
  const auto& members = group_->members;
  if (estimator_ && estimator_->members() == members) return;
  if (members.size() < 3) {
    estimator_.reset();
    return;
  }
  // Continue from the newest estimate of this group (ours or the previous estimator's), with the
  // current members: a member that left drops out, a new one enters at its present position.
  const auto& mine = estimates_[group_->group_id];
  const auto* newest = mine.newest_where(~msg::Step{0}, [](const msg::GroupEstimate& e) { return !e.state.empty(); });
  const msg::GroupEstimate* last = newest ? &newest->value : nullptr;
  bool imported = false;
  if (last) {
    msg::GroupEstimate e = *last;
    e.targets.clear();
    for (const msg::AgentId a : members) {
      std::optional<Vec3> t = strategies::GroupEstimator::target_of(*last, a);
      if (!t) {
        if (a == cfg_.id) t = pose_.position;
        else if (const msg::Pose* q = peer_pose_at(a, k - 1)) t = q->position;
        else t = pose_.position;
      }
      e.targets.push_back(msg::FormationTarget{a, *t});
    }
    auto g = strategies::GroupEstimator::import_state(cfg_.switching.group, e, cfg_.id);
    if (g) {
      const bool takeover = last->estimator_id != cfg_.id;
      estimator_.emplace(std::move(*g));
      imported = true;
      if (takeover)
        event(pr, "estimator_takeover",
              nlohmann::json{{"agent", cfg_.id}, {"group", group_->group_id}, {"from_step", last->step},
                             {"previous_estimator", last->estimator_id}, {"members", members}}
                  .dump());
    }
  }
  if (!imported) estimator_.emplace(cfg_.switching.group, group_->group_id, members, cfg_.id);
}

// ---- the step ----

bool AgentLogic::cooperative_step(msg::Step k, bool force, Progress& pr, Vec3* move) {
  const msg::GroupId gid = group_->group_id;
  const auto& members = group_->members;
  if (phase_ == Phase::Gated) {  // A: our measurement of step k-1
    pending_.clear();
    share_own_reading(k, gid, pr);
    phase_ = Phase::Measured;
  }
  if (phase_ == Phase::Measured) {  // B: every member's measurement; the estimator's filter step
    // The members' measurements of step k-1, in member (id) order.
    static const StepMeasurements kNone;
    const StepMeasurements* step_ms = measurements_.find(k - 1);
    const StepMeasurements& all = step_ms ? *step_ms : kNone;
    std::vector<msg::Measurement>& have = coop_have_;
    have.clear();
    std::optional<msg::AgentId> lacking;
    for (const msg::AgentId a : members) {
      const msg::Measurement* m = of_agent(all, a);
      if (m && m->group_id == gid) have.push_back(*m);
      else if (!lacking) lacking = a;
    }
    if (lacking && !force) {
      describe_wait(pr, [&] { return "the measurement of step " + std::to_string(k - 1) + " of member " + std::to_string(*lacking); });
      return false;
    }
    std::vector<msg::Measurement>& ms = coop_ms_;
    ms.clear();
    bool complete = !lacking;
    for (const auto& m : have) {
      if (m.missing) complete = false;
      else ms.push_back(m);
    }
    // The SNR back-switch (eq. (99)-(100)), in every member: the prediction made before these
    // readings (the estimate of the previous step at the new positions).
    const auto* prev_entry = estimates_[gid].newest_where(k - 1, [](const msg::GroupEstimate& e) { return !e.state.empty(); });
    const msg::GroupEstimate* prev = prev_entry ? &prev_entry->value : nullptr;
    std::vector<strategies::SnrSample>& samples = coop_samples_;
    samples.clear();
    if (prev)
      for (const auto& m : ms)
        samples.push_back({m.agent_id, m.value, strategies::GroupEstimator::predicted_reading(*prev, m.position)});
    // Once per step (phase B can run again, below, when this agent becomes the estimator).
    if (snr_step_ != k - 1) {
      snr_step_ = k - 1;
      snr_back_ = snr_ && snr_->push(k - 1, samples) && cfg_.switching.switch_back;
    }
    computed_estimate_ = group_->estimator == cfg_.id;
    if (group_->estimator == cfg_.id) {
      adopt_estimator(k, pr);
      msg::GroupEstimate e;
      bool stepped = false;
      if (estimator_ && complete) {
        auto r = estimator_->step(k - 1, ms);
        if (r) {
          e = *r;
          stepped = true;
        } else {
          event(pr, "group_step_skipped",
                nlohmann::json{{"group", gid}, {"step", k - 1}, {"why", r.error().message}}.dump());
        }
      }
      if (!stepped) {
        // Hold: the filter keeps its state and every member stays where it is this step.
        if (estimator_) e = estimator_->export_state();
        e.group_id = gid;
        e.step = k - 1;
        e.targets.clear();
        for (const msg::AgentId a : members) {
          Vec3 at = pose_.position;
          if (const msg::Measurement* m = of_agent(have, a)) at = m->position;
          e.targets.push_back(msg::FormationTarget{a, at});
        }
      }
      e.estimator_id = cfg_.id;
      e.epoch = group_->epoch;
      if (snr_ && snr_->beta()) {
        e.snr = *snr_->beta();
        if (estimator_) estimator_->set_snr(e.snr);
      }
      e.dissolve = snr_back_;
      on_group_estimate(e);
      pr.out.estimates.push_back(std::move(e));
    } else {
      estimator_.reset();
    }
    phase_ = Phase::Estimated;
  }
  // C: move to our target in the estimate of step k-1.
  const auto& mine = estimates_[gid];
  const msg::GroupEstimate* e = mine.find(k - 1);
  if (!e && group_->estimator == cfg_.id && !computed_estimate_) {
    // We passed B as a plain member, and the group's view has since made us the estimator (the
    // previous one left before publishing step k-1): compute it ourselves rather than wait.
    phase_ = Phase::Measured;
    return cooperative_step(k, force, pr, move);
  }
  if (!e && !force) {
    describe_wait(pr, [&] { return "the group estimate of step " + std::to_string(k - 1) + " from agent " + std::to_string(group_->estimator); });
    return false;
  }
  if (!e && !mine.empty()) e = &mine.newest()->value;
  *move = Vec3::Zero();
  if (e)
    if (const auto t = strategies::GroupEstimator::target_of(*e, cfg_.id)) *move = *t - pose_.position;
  if (e && e->dissolve) {
    const std::string why = "SNR back-switch at step " + std::to_string(e->step) + " (beta " + std::to_string(e->snr) + " dB)";
    become_individual();
    emit_switch(pr, k, msg::Mode::Cooperative, msg::Mode::Individual, why);
    pr.out.dissolve = true;
  }
  return true;
}

// ---- the team strategies (tracking, surface): every agent steps the same team ----

// Phase A of a cooperative or team step: our reading of step k-1 as a measurement (marked
// missing when it did not arrive), kept and published.
void AgentLogic::share_own_reading(msg::Step k, msg::GroupId gid, Progress& pr) {
  msg::Measurement m;
  m.agent_id = cfg_.id;
  m.step = k - 1;
  m.group_id = gid;
  if (const Sample* own = own_by_step_.find(k - 1)) {
    m.position = own->position;
    m.value = own->value;
    if (team_) {  // tracking: the bearings (one per target)
      if (const auto* b = own_bearings_.find(k - 1)) m.bearings = *b;
    }
  } else {
    m.position = pose_.position;
    m.missing = true;
  }
  bool fresh = false;
  if (StepMeasurements* slot = measurements_.put(k - 1, &fresh)) {
    if (fresh) slot->clear();
    set_of_agent(*slot, m);
  }
  pr.out.measurements.push_back(std::move(m));
}

bool AgentLogic::team_member_live(msg::AgentId a) const {
  // Every agent of the team but those known to be gone: a peer not seen yet is waited for too (its
  // pose can reach us after the world's clock; the shell waits for every peer's writers before
  // the first pose, so only a peer that never started stays unseen: the shell forces that step,
  // and team_measurements then counts the peer as gone). Leaving a peer out of a step would give
  // this agent a team unlike the others'.
  if (a == cfg_.id || live_peers_.count(a)) return true;
  return !gone_peers_.count(a);
}

bool AgentLogic::team_measurements(msg::Step k, bool force, Progress& pr) {
  static const StepMeasurements kNone;
  const StepMeasurements* step_ms = measurements_.find(k - 1);
  const StepMeasurements& all = step_ms ? *step_ms : kNone;
  team_have_.assign(static_cast<std::size_t>(cfg_.agent_count), nullptr);
  for (msg::AgentId a = 0; a < static_cast<msg::AgentId>(cfg_.agent_count); ++a) {
    const msg::Measurement* m = of_agent(all, a);
    if (!m && team_member_live(a)) {
      if (!force) {
        describe_wait(pr, [&] { return "the measurement of step " + std::to_string(k - 1) + " of agent " + std::to_string(a); });
        return false;
      }
      if (a != cfg_.id && !peers_.count(a)) gone_peers_.insert(a);  // never seen, even when a step had to be forced
    }
    if (m && !m->missing) team_have_[a] = m;
  }
  return true;
}

int AgentLogic::lowest_live(const std::vector<int>& members) const {
  for (const int a : members)
    if (team_member_live(static_cast<msg::AgentId>(a))) return a;
  return -1;
}

std::vector<msg::AgentId> AgentLogic::live_members(const std::vector<int>& members) const {
  std::vector<msg::AgentId> live;
  for (const int a : members)
    if (team_member_live(static_cast<msg::AgentId>(a))) live.push_back(static_cast<msg::AgentId>(a));
  std::sort(live.begin(), live.end());
  return live;
}

namespace {
// The service's group holds every one of `live` (and, a dead member's lease not yet expired,
// perhaps more).
bool committed_with(const Membership& m, const std::vector<msg::AgentId>& live) {
  return m.role == Membership::Role::Member && std::includes(m.members.begin(), m.members.end(), live.begin(), live.end());
}
}  // namespace

bool AgentLogic::tracking_group_committed(bool force, Progress& pr) {
  // Alg. 6.4.1 starts with pairs: the group-formation service commits each one, its lowest live
  // member asking for the others (its preferred candidates, so that the pair is the scenario's).
  const std::vector<msg::AgentId> live = live_members(team_->group_of(static_cast<int>(cfg_.id)).members);
  if (live.size() < 2 || committed_with(membership_, live)) return true;
  if (live.front() == cfg_.id && membership_.role == Membership::Role::Free && (!asked_ || membership_.refused > refused_at_ask_)) {
    HelpRequest h;
    h.n_min = static_cast<std::uint32_t>(live.size());
    h.reason = "Alg. 6.4.1: a tracking group of " + std::to_string(live.size());
    for (const msg::AgentId a : live)
      if (a != cfg_.id) h.candidates.push_back(a);
    pr.out.help = std::move(h);
    asked_ = true;
    refused_at_ask_ = membership_.refused;
  }
  if (force) return true;  // the team's groups stand without the service's commit
  describe_wait(pr, [&] {
    std::string who;
    for (const msg::AgentId a : live) who += (who.empty() ? "" : ", ") + std::to_string(a);
    return "the group-formation service to commit the tracking group {" + who + "}";
  });
  return false;
}

std::vector<int> AgentLogic::members_of_target(int target) const {
  std::vector<int> out;
  for (const auto& g : team_->groups())
    if (g.target == target) out.insert(out.end(), g.members.begin(), g.members.end());
  return out;
}

bool AgentLogic::tracking_merge_committed(int target, msg::Step k, bool force, Progress& pr) {
  // Alg. 6.4.1 S7 through the group-formation service: the leader of the target's group with the
  // lowest members proposes a merge to each other group's leader of that target in turn (the
  // protocol's merge keeps the group whose leader has the lower id and recruits the other's
  // members). Its members wait until the service's group holds all of them.
  const std::vector<msg::AgentId> live = live_members(members_of_target(target));
  if (committed_with(membership_, live)) return true;
  if (!live.empty() && live.front() == cfg_.id && membership_.role == Membership::Role::Member) {
    for (const auto& g : team_->groups()) {
      if (g.target != target) continue;
      const std::vector<msg::AgentId> theirs = live_members(g.members);
      if (theirs.empty() || committed_with(membership_, theirs)) continue;  // ours, or absorbed already
      const msg::Pose* pose = peer_pose_at(theirs.front(), k - 1);
      const msg::GroupId gid = pose ? pose->group_id : 0;
      if (gid == 0) break;  // not in a group (yet): nothing to merge with this step
      const auto asked = merge_asked_.find(gid);
      if (asked == merge_asked_.end() || k >= asked->second + 10) {  // again after 10 steps
        pr.out.merge = MergeRequest{gid, theirs.front(), "Alg. 6.4.1: the merge condition failed at step " + std::to_string(k - 1)};
        merge_asked_[gid] = k;
      }
      break;  // one group at a time (the protocol runs one merge proposal)
    }
  }
  if (force) return false;  // the team merges at a later step, once the service has
  describe_wait(pr, [&] { return "the group-formation service to merge the groups of target " + std::to_string(target) + " (Alg. 6.4.1)"; });
  return false;
}

bool AgentLogic::merge_visible(int target, msg::Step k) const {
  // Every agent decides from the same data, the poses of step k-1 (the gate has them all): the
  // service has merged the target's groups when all their live members were in one group.
  const std::vector<msg::AgentId> live = live_members(members_of_target(target));
  msg::GroupId common = 0;
  for (const msg::AgentId a : live) {
    const msg::Pose* p = a == cfg_.id ? &pose_ : peer_pose_at(a, k - 1);
    const msg::GroupId gid = p ? p->group_id : 0;
    if (gid == 0 || (common != 0 && gid != common)) return false;
    common = gid;
  }
  return live.size() >= 2;
}

bool AgentLogic::tracking_step(msg::Step k, bool force, Progress& pr, Vec3* move) {
  const int self = static_cast<int>(cfg_.id);
  if (phase_ == Phase::Gated) {  // A: our bearings of step k-1, for every agent's team
    share_own_reading(k, team_->group_of(self).id, pr);
    phase_ = Phase::Measured;
  }
  if (phase_ == Phase::Measured) {  // B: every live agent's bearings of k-1; the team's step
    if (!team_measurements(k, force, pr)) return false;
    // The merges the service committed during the last step (S7), before this step's update.
    for (auto it = merge_due_.begin(); it != merge_due_.end();) {
      if (!merge_visible(it->first, k)) {
        ++it;
        continue;
      }
      const std::uint32_t before = team_->group_of(self).id;
      const tracking::TeamGroup& g = team_->merge(it->first);
      event(pr, "groups_merged",
            nlohmann::json{{"agent", cfg_.id}, {"step", it->second}, {"merged_before_step", k - 1}, {"target", g.target},
                           {"group", g.id}, {"previous_group", before}, {"members", g.members},
                           {"service_group", pose_.group_id}}
                .dump());
      it = merge_due_.erase(it);
      merge_asked_.clear();
    }
    if (!tracking_group_committed(force, pr)) return false;
    team_bearings_.clear();
    const auto targets = static_cast<std::size_t>(team_->params().targets);
    for (std::size_t a = 0; a < team_have_.size(); ++a)  // in id order: every agent steps the same team
      if (const msg::Measurement* m = team_have_[a]; m && m->bearings.size() == targets)
        for (std::size_t j = 0; j < targets; ++j)
          if (std::isfinite(m->bearings[j]))
            team_bearings_.push_back({static_cast<int>(a), m->position.head<2>(), m->bearings[j], static_cast<int>(j)});
    if (team_->step(team_bearings_))
      for (const int t : team_->due()) merge_due_.emplace(t, k - 1);
    phase_ = Phase::Merging;
  }
  if (phase_ == Phase::Merging) {  // B': our group's merge (S7): wait until the service has committed it
    const int mine = team_->group_of(self).target;
    if (const auto due = merge_due_.find(mine); due != merge_due_.end() && !tracking_merge_committed(mine, k, force, pr) && !force)
      return false;
    // The lowest live member publishes its group's estimate of step k-1 (the record of the run).
    const tracking::TeamGroup& g = team_->group_of(self);
    if (lowest_live(g.members) == self && g.initialised) {
      msg::GroupEstimate e;
      e.group_id = g.id;
      e.step = k - 1;
      e.estimator_id = cfg_.id;
      e.center = Vec3(g.centre.x(), g.centre.y(), 0.0);
      e.value = g.cost;  // eq. (117)
      const tracking::Vec4& st = g.ekf.state();
      const tracking::Mat4& cov = g.ekf.covariance();
      e.state.assign(st.data(), st.data() + 4);
      e.covariance.assign(cov.data(), cov.data() + 16);
      e.filter = "ekf";
      for (std::size_t j = 0; j < g.members.size() && j < g.slots.size(); ++j)
        e.targets.push_back(msg::FormationTarget{static_cast<msg::AgentId>(g.members[j]),
                                                 Vec3(g.slots[j].x(), g.slots[j].y(), 0.0)});
      pr.out.estimates.push_back(std::move(e));
    }
    phase_ = Phase::Estimated;
  }
  // C: to our slot of the formation (limit_motion keeps it within max_step).
  *move = Vec3::Zero();
  if (const auto slot = team_->slot_of(self)) move->head<2>() = *slot - pose_.position.head<2>();
  return true;
}

bool AgentLogic::surface_step(msg::Step k, bool force, Progress& pr) {
  const int self = static_cast<int>(cfg_.id);
  if (phase_ == Phase::Gated) {  // A: our reading of step k-1 (taken at our slot of the formation)
    share_own_reading(k, 1, pr);
    phase_ = Phase::Measured;
  }
  if (phase_ == Phase::Measured) {  // B: every agent's reading of k-1; the team's step
    if (!team_measurements(k, force, pr)) return false;
    std::string lacking;
    for (std::size_t a = 0; a < team_have_.size(); ++a)
      if (!team_have_[a]) lacking += (lacking.empty() ? "" : ", ") + std::to_string(a);
    if (!lacking.empty()) {
      // Prop. 7.2.4 needs all N readings of a step: without one the formation holds this step.
      event(pr, "surface_step_skipped",
            nlohmann::json{{"agent", cfg_.id}, {"step", k - 1}, {"missing", lacking}}.dump());
    } else {
      VecX y(cfg_.agent_count);
      for (std::size_t a = 0; a < team_have_.size(); ++a) y[static_cast<Eigen::Index>(a)] = team_have_[a]->value;
      surface_->step(y);
      std::vector<int> all(static_cast<std::size_t>(cfg_.agent_count));
      for (std::size_t a = 0; a < all.size(); ++a) all[a] = static_cast<int>(a);
      if (lowest_live(all) == self) {  // the record of the run: what the team estimated
        const surface::SurfaceRecord& r = surface_->last();
        msg::GroupEstimate e;
        e.group_id = 1;
        e.step = k - 1;
        e.estimator_id = cfg_.id;
        e.center = r.centre;
        e.value = r.estimated_value;
        e.gradient = r.gradient;
        e.state = {r.estimated_value, r.gradient.x(), r.gradient.y(), r.gradient.z(), r.x1.x(), r.x1.y(),
                   r.x1.z(),          r.kappa1,       r.kappa2,       r.kappa_g};
        e.covariance.assign(r.covariance.data(), r.covariance.data() + 16);
        e.hessian.assign(r.hessian.data(), r.hessian.data() + 9);
        e.filter = "surface";
        for (std::size_t a = 0; a < surface_->formation().size(); ++a)
          e.targets.push_back(msg::FormationTarget{static_cast<msg::AgentId>(a), surface_->formation()[a]});
        pr.out.estimates.push_back(std::move(e));
      }
    }
    phase_ = Phase::Estimated;
  }
  // C: to our slot of the next formation, exactly (the ideal formation control of Sec. 7.2.2).
  place_at_ = surface_->formation()[static_cast<std::size_t>(self)];
  return true;
}

Vec3 AgentLogic::estimate_gradient() {
  const auto perturb = [&]() {
    Vec3 d(rng_.normal(), rng_.normal(), cfg_.dims == 3 ? rng_.normal() : 0.0);
    return Vec3(cfg_.gradient.perturbation * d);
  };
  const std::size_t n = history_.size();
  if (n >= 3) {
    const auto& a = history_[n - 1];
    const auto& b = history_[n - 2];
    const auto& c = history_[n - 3];
    if (auto g = gradient_from_three(a.position, a.value, b.position, b.value, c.position, c.value,
                                     cfg_.gradient.singular_tol))
      return *g;
  }
  if (n >= 2) {
    // eq. (52): R singular (or only two readings): derivative along the move plus a perturbation
    // that bends the path so that eq. (50)-(51) become solvable again.
    const auto& a = history_[n - 1];
    const auto& b = history_[n - 2];
    return gradient_along_move(a.position, a.value, b.position, b.value) + perturb();
  }
  return Vec3::Zero();
}

Vec3 AgentLogic::individual_move() {
  const Vec3 g = estimate_gradient();
  if (history_.size() >= 2 && g.norm() > 0.0) {
    last_gradient_ = g;
    return -cfg_.gradient.step * g / g.norm();  // eq. (49)
  }
  // Fewer than two readings: no gradient yet. Take an exploratory step in a seeded random
  // direction so that the next readings span a direction.
  Vec3 d(rng_.normal(), rng_.normal(), cfg_.dims == 3 ? rng_.normal() : 0.0);
  if (d.norm() > 0.0) return cfg_.gradient.step * d / d.norm();
  return Vec3::Zero();
}

Vec3 AgentLogic::fish_move() {
  // Sec. 5.3: own reading, neighbours' positions on the line (agents id-1 and id+1) at step k-1.
  if (history_.empty()) return Vec3::Zero();
  strategies::FishNeighbours nb;
  if (cfg_.id > 0)
    if (const msg::Pose* q = peer_pose_at(cfg_.id - 1, step_ - 1)) nb.left = q->position;
  if (static_cast<int>(cfg_.id) + 1 < cfg_.agent_count)
    if (const msg::Pose* q = peer_pose_at(cfg_.id + 1, step_ - 1)) nb.right = q->position;
  const Vec3 v = fish_->step(history_.back().value, pose_.position, nb);
  return v * cfg_.dt;
}

Vec3 AgentLogic::limit_motion(const Vec3& move) {
  Vec3 m = move;
  if (cfg_.dims == 2) m.z() = 0.0;
  const double len = m.norm();
  if (len > cfg_.max_step) m *= cfg_.max_step / len;
  if (cfg_.motion == Motion::Unicycle && m.norm() > 0.0 && cfg_.max_turn_rate > 0.0) {
    // Unicycle: the heading turns by at most max_turn_rate per step; the agent moves along it.
    const double want = std::atan2(m.y(), m.x());
    double turn = std::remainder(want - pose_.heading, 2.0 * M_PI);
    turn = std::clamp(turn, -cfg_.max_turn_rate, cfg_.max_turn_rate);
    const double heading = pose_.heading + turn;
    const double len2 = m.head<2>().norm() * std::max(0.0, std::cos(want - heading));
    m.x() = len2 * std::cos(heading);
    m.y() = len2 * std::sin(heading);
  }
  return m;
}

void AgentLogic::finish_step(msg::Step k, double time_s, const Vec3& move, Progress& pr) {
  // The surface strategy places the agent on its formation slot (no max_step: Sec. 7.2.2 assumes
  // the formation control achieved); every other strategy moves by at most max_step.
  const Vec3 m = place_at_ ? Vec3(*place_at_ - pose_.position) : limit_motion(move);
  if (place_at_) {
    pose_.position = *place_at_;
    place_at_.reset();
  } else {
    pose_.position += m;
  }
  pose_.step = k;
  pose_.time_s = time_s;
  pose_.velocity = m / cfg_.dt;
  if (m.head<2>().norm() > 0.0) pose_.heading = std::atan2(m.y(), m.x());
  pose_.mode = mode_;
  if (mode_ == msg::Mode::Tracking)  // the service's group (the shells stamp the same on the wire)
    pose_.group_id = membership_.role == Membership::Role::Member ? membership_.group_id : 0;
  else
    pose_.group_id = (mode_ == msg::Mode::Cooperative && group_) ? group_->group_id : 0;
  for (auto& x : pending_) pr.out.measurements.push_back(std::move(x));
  pending_.clear();
  phase_ = Phase::Done;
  pr.done = true;
  pr.out.pose = pose_;
}

Progress AgentLogic::advance(msg::Step k, double time_s, bool force) {
  Progress pr;
  advance(k, time_s, force, pr);
  return pr;
}

void AgentLogic::advance(msg::Step k, double time_s, bool force, Progress& pr) {
  pr.done = false;
  pr.waiting_for.clear();
  StepOutput& o = pr.out;
  o.measurements.clear();
  o.estimates.clear();
  o.switches.clear();
  o.events.clear();
  o.help.reset();
  o.merge.reset();
  o.dissolve = false;
  if (step_ != k) {
    step_ = k;
    phase_ = Phase::Begin;
  } else if (phase_ == Phase::Done) {
    pr.done = true;
    pr.out.pose = pose_;
    return;
  }
  if (phase_ == Phase::Begin) {
    if (!force && uses_peers() && !gate(k, pr)) return;
    phase_ = Phase::Gated;
    // Our pose k-1 said Requesting: go ahead, or give way to a lower id that asked at the same step.
    if (mode_ == msg::Mode::Requesting && !asked_) {
      std::optional<msg::AgentId> lower;
      for (const auto& [id, poses] : peers_) {
        const msg::Pose* q = peer_pose_at(id, request_step_);
        if (id < cfg_.id && q && q->step == request_step_ && q->mode == msg::Mode::Requesting) {
          lower = id;
          break;
        }
      }
      if (lower) {
        mode_ = msg::Mode::Individual;
        if (raz_) raz_->reset();
        emit_switch(pr, request_step_, msg::Mode::Requesting, msg::Mode::Individual,
                    "agent " + std::to_string(*lower) + " asked at the same step");
      } else {
        pr.out.help = size_request();
        last_n_min_ = pr.out.help->n_min;
        asked_ = true;
        refused_at_ask_ = membership_.refused;
        event(pr, "help_requested",
              nlohmann::json{{"agent", cfg_.id}, {"step", request_step_}, {"n_min", last_n_min_},
                             {"reason", pr.out.help->reason}}
                  .dump());
        if (!force) {
          describe_wait(pr, [] { return std::string("the group-formation service to take the request"); });
          return;
        }
      }
    }
  }
  // Our request: committed, refused, or still running.
  if (mode_ == msg::Mode::Requesting && asked_) {
    if (membership_.role == Membership::Role::Member && !left(membership_)) {
      asked_ = false;
      mode_ = msg::Mode::Individual;
      group_ = membership_;
      coop_start_ = k + static_cast<msg::Step>(cfg_.switching.request_delay);
      emit_switch(pr, request_step_, msg::Mode::Requesting, msg::Mode::Cooperative,
                  "group " + std::to_string(membership_.group_id) + " of " + std::to_string(membership_.members.size()));
    } else if (membership_.refused > refused_at_ask_) {
      asked_ = false;
      mode_ = msg::Mode::Individual;
      if (raz_) raz_->reset();
      // The cooperative strategy has no individual phase to fall back on: it asks again from
      // this step's pose (a refusal at start-up, e.g. candidates not yet reachable, is not final).
      ask_again_ = cfg_.strategy == Strategy::Cooperative;
      emit_switch(pr, request_step_, msg::Mode::Requesting, msg::Mode::Individual,
                  "refused: " + membership_.refusal + (ask_again_ ? "; asking again at step " + std::to_string(k) : ""));
    } else if (!force) {
      describe_wait(pr, [&] { return "the outcome of this agent's request for help of step " + std::to_string(request_step_); });
      return;
    }
  }
  // Membership: join a group that formed around us, follow its changes, leave when it is gone.
  if (raz_ && mode_ != msg::Mode::Requesting) {
    const bool member = membership_.role == Membership::Role::Member && !left(membership_);
    if (member && !group_) {
      group_ = membership_;
      coop_start_ = k + static_cast<msg::Step>(cfg_.switching.request_delay);
    } else if (member && group_->group_id == membership_.group_id) {
      group_ = membership_;
    } else if (group_ && !member && (phase_ == Phase::Gated || mode_ != msg::Mode::Cooperative)) {
      // Leaving takes effect when a step starts, never in the middle of a cooperative one: a
      // member that hears mid-step that its group is gone (another member's Dissolve after the
      // SNR back-switch, whose decision travels in the estimate of step k-1) still completes
      // the step on the data the others use. When the news arrives then cannot change the run.
      const bool was = mode_ == msg::Mode::Cooperative;
      become_individual();
      if (was) emit_switch(pr, k, msg::Mode::Cooperative, msg::Mode::Individual, "no longer in the group");
    }
    if (group_ && mode_ != msg::Mode::Cooperative && k >= coop_start_) start_cooperation(k, pr);
  }

  Vec3 move = Vec3::Zero();
  if (mode_ == msg::Mode::Cooperative) {
    if (!cooperative_step(k, force, pr, &move)) return;
  } else if (team_) {
    if (!tracking_step(k, force, pr, &move)) return;
  } else if (surface_) {
    if (!surface_step(k, force, pr)) return;
  } else if (fish_) {
    move = fish_move();
    fresh_.clear();
  } else {
    move = individual_move();
    // Alg. 6.1.4: the Razumikhin condition on the readings that arrived since the last step.
    // strategy.groups: one (the thesis's runs): no request while a peer cooperates.
    bool fired = false;
    if (raz_)
      for (const Sample& s : fresh_) fired = raz_->push(s.step, s.value) || fired;
    fresh_.clear();
    if (fired && mode_ == msg::Mode::Individual && !group_ && cfg_.strategy == Strategy::Switching) {
      bool peer_cooperating = false;
      if (cfg_.switching.one_group)
        for (const auto& [id, poses] : peers_)
          if (const msg::Pose* q = peer_pose_at(id, k - 1))
            peer_cooperating |= q->group_id != 0 || q->mode == msg::Mode::Cooperative;
      if (!peer_cooperating) {
        mode_ = msg::Mode::Requesting;
        request_step_ = k;
        asked_ = false;
      }
    }
  }
  if (ask_again_ && mode_ == msg::Mode::Individual && !group_) {
    mode_ = msg::Mode::Requesting;
    request_step_ = k;
    asked_ = false;
  }
  ask_again_ = false;
  finish_step(k, time_s, move, pr);
  return;
}

StepOutput AgentLogic::act(msg::Step k, double time_s) {
  Progress p;
  advance(k, time_s, true, p);
  return std::move(p.out);
}

}  // namespace swarm::agent
