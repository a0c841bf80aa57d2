#include "strategy/group_seeking.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace swarm::agent::detail {
namespace {
const AgentConfig& checked(const AgentConfig& cfg) {
  if (cfg.dims != 2) throw std::invalid_argument("the cooperative strategies run on 2D fields");
  if (cfg.switching.request_delay < 0) throw std::invalid_argument("request_delay must be >= 0");
  return cfg;
}
}  // namespace

GroupSeeking::GroupSeeking(AgentCore& core)
    : AgentStrategy(core), seeker_(gradient_seeker(checked(core.cfg))), raz_(core.cfg.switching.razumikhin) {}

// ---- inputs ----

void GroupSeeking::on_reading(const msg::Reading& r) {
  const Sample s{r.step, r.position, r.value};
  core_.keep(s);
  fresh_.push_back(s);
  if (core_.mode == msg::Mode::Individual || core_.mode == msg::Mode::Requesting) path_.push_back(s);
  core_.queue_measurement(r);
}

void GroupSeeking::on_group_estimate(const msg::GroupEstimate& e) {
  auto& g = estimates_[e.group_id];
  if (msg::GroupEstimate* slot = g.put(e.step)) *slot = e;
  // At most a few other groups' estimates (a group we may be about to join).
  for (auto it = estimates_.begin(); estimates_.size() > 4 && it != estimates_.end();)
    it = (group_ && it->first == group_->group_id) || it->first == e.group_id ? std::next(it) : estimates_.erase(it);
}

void GroupSeeking::on_membership(const Membership& m) {
  if (left_group_ && !left(m)) left_group_.reset();
}

bool GroupSeeking::left(const Membership& m) const {
  return left_group_ && m.role == Membership::Role::Member && m.group_id == *left_group_;
}

// ---- helpers ----

void GroupSeeking::emit_switch(Progress& pr, msg::Step s, msg::Mode from, msg::Mode to, const std::string& reason) {
  msg::SwitchRequest sw;
  sw.agent_id = core_.cfg.id;
  sw.step = s;
  sw.from = from;
  sw.to = to;
  sw.n_min = last_n_min_;
  sw.position = core_.pose.position;
  sw.reason = reason;
  core_.resolve_request(sw);
  pr.out.switches.push_back(std::move(sw));
}

HelpRequest GroupSeeking::size_request() {
  const AgentConfig& cfg = core_.cfg;
  HelpRequest h;
  const auto all = static_cast<std::uint32_t>(cfg.agent_count);
  if (everyone_joins()) {
    h.n_min = all;
    h.reason = "every agent joins (n_min: all)";
    // Every other live agent, by id: the group is all of them, so whom to ask depends on no pose.
    // (Left to the service, the candidates would be the free agents whose poses it has seen, and
    // at step 0 over DDS that is whichever poses have arrived.)
    for (msg::AgentId a = 0; a < all; ++a)
      if (a != cfg.id && core_.team_member_live(a)) h.candidates.push_back(a);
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
  std::vector<Vec2> pos{core_.pose.position.head<2>()};
  std::vector<msg::AgentId> ids{cfg.id};
  for (const auto& [id, poses] : core_.peers)
    if (const msg::Pose* q = core_.peer_pose_at(id, core_.step - 1);
        q && q->group_id == 0 && (q->mode == msg::Mode::Individual || q->mode == msg::Mode::Starting)) {
      pos.push_back(q->position.head<2>());
      ids.push_back(id);
    }
  MatX all_pos(2, static_cast<Eigen::Index>(pos.size()));
  for (std::size_t j = 0; j < pos.size(); ++j) all_pos.col(static_cast<Eigen::Index>(j)) = pos[j];
  const strategies::GroupChoice c = strategies::choose_group(ys, path, all_pos, 0, cfg.switching.sizing);
  for (std::size_t j = 1; j < c.members.size(); ++j)
    h.candidates.push_back(ids[static_cast<std::size_t>(c.members[j])]);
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

void GroupSeeking::become_individual() {
  const Membership& ms = core_.membership;
  if (group_ && ms.role == Membership::Role::Member && ms.group_id == group_->group_id) left_group_ = group_->group_id;
  core_.mode = msg::Mode::Individual;
  group_.reset();
  estimator_.reset();
  snr_.reset();
  snr_back_ = false;
  core_.history.clear();
  fresh_.clear();
  raz_.reset();
  core_.measurements.clear();
  estimates_.clear();
}

void GroupSeeking::start_cooperation(msg::Step k, Progress& pr) {
  core_.mode = msg::Mode::Cooperative;
  snr_.emplace(core_.cfg.switching.snr);
  snr_step_ = ~msg::Step{0};
  snr_->start(k - 1);  // T_s: the step of the first cooperative measurement
  snr_back_ = false;
  fresh_.clear();
  emit_switch(pr, k, msg::Mode::Individual, msg::Mode::Cooperative,
              "group " + std::to_string(group_->group_id) + " of " + std::to_string(group_->members.size()) +
                  " (n_min " + std::to_string(group_->n_min) + ")");
}

void GroupSeeking::adopt_estimator(msg::Step k, Progress& pr) {
  const msg::AgentId self = core_.cfg.id;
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
      if (!t) {  // where it was at step k-1, or where we are when we do not know (or it is us)
        const msg::Pose* q = a == self ? nullptr : core_.peer_pose_at(a, k - 1);
        t = q ? q->position : core_.pose.position;
      }
      e.targets.push_back(msg::FormationTarget{a, *t});
    }
    auto g = strategies::GroupEstimator::import_state(core_.cfg.switching.group, e, self);
    if (g) {
      const bool takeover = last->estimator_id != self;
      estimator_.emplace(*g);
      imported = true;
      if (takeover)
        core_.event(pr, "estimator_takeover",
                    nlohmann::json{{"agent", self},
                                   {"group", group_->group_id},
                                   {"from_step", last->step},
                                   {"previous_estimator", last->estimator_id},
                                   {"members", members}}
                        .dump());
    }
  }
  if (!imported) estimator_.emplace(core_.cfg.switching.group, group_->group_id, members, self);
}

// ---- the step ----

bool GroupSeeking::begin(msg::Step, bool force, Progress& pr) {
  // Our pose k-1 said Requesting: go ahead, or give way to a lower id that asked at the same step.
  if (core_.mode != msg::Mode::Requesting || asked_) return true;
  std::optional<msg::AgentId> lower;
  for (const auto& [id, poses] : core_.peers) {
    const msg::Pose* q = core_.peer_pose_at(id, request_step_);
    if (id < core_.cfg.id && q && q->step == request_step_ && q->mode == msg::Mode::Requesting) {
      lower = id;
      break;
    }
  }
  if (lower) {
    core_.mode = msg::Mode::Individual;
    raz_.reset();
    emit_switch(pr, request_step_, msg::Mode::Requesting, msg::Mode::Individual,
                "agent " + std::to_string(*lower) + " asked at the same step");
    return true;
  }
  pr.out.help = size_request();
  last_n_min_ = pr.out.help->n_min;
  asked_ = true;
  refused_at_ask_ = core_.membership.refused;
  core_.event(
      pr, "help_requested",
      nlohmann::json{
          {"agent", core_.cfg.id}, {"step", request_step_}, {"n_min", last_n_min_}, {"reason", pr.out.help->reason}}
          .dump());
  if (force) return true;
  core_.describe_wait(pr, [] { return std::string("the group-formation service to take the request"); });
  return false;
}

bool GroupSeeking::step(msg::Step k, bool force, Progress& pr, Vec3& move) {
  const Membership& ms = core_.membership;
  msg::Mode& mode = core_.mode;
  // Our request: committed, refused, or still running.
  if (mode == msg::Mode::Requesting && asked_) {
    if (ms.role == Membership::Role::Member && !left(ms)) {
      asked_ = false;
      mode = msg::Mode::Individual;
      group_ = ms;
      coop_start_ = k + static_cast<msg::Step>(core_.cfg.switching.request_delay);
      emit_switch(pr, request_step_, msg::Mode::Requesting, msg::Mode::Cooperative,
                  "group " + std::to_string(ms.group_id) + " of " + std::to_string(ms.members.size()));
    } else if (ms.refused > refused_at_ask_) {
      asked_ = false;
      mode = msg::Mode::Individual;
      raz_.reset();
      // The cooperative strategy has no individual phase to fall back on: it asks again from
      // this step's pose (a refusal at start-up, e.g. candidates not yet reachable, is not final).
      ask_again_ = asks_again_when_refused();
      emit_switch(pr, request_step_, msg::Mode::Requesting, msg::Mode::Individual,
                  "refused: " + ms.refusal + (ask_again_ ? "; asking again at step " + std::to_string(k) : ""));
    } else if (!force) {
      core_.describe_wait(
          pr, [&] { return "the outcome of this agent's request for help of step " + std::to_string(request_step_); });
      return false;
    }
  }
  // Membership: join a group that formed around us, follow its changes, leave when it is gone.
  if (mode != msg::Mode::Requesting) {
    const bool member = ms.role == Membership::Role::Member && !left(ms);
    if (member && !group_) {
      group_ = ms;
      coop_start_ = k + static_cast<msg::Step>(core_.cfg.switching.request_delay);
    } else if (member && group_->group_id == ms.group_id) {
      group_ = ms;
    } else if (group_ && !member && (core_.phase == Phase::Gated || mode != msg::Mode::Cooperative)) {
      // Leaving takes effect when a step starts, never in the middle of a cooperative one: a
      // member that hears mid-step that its group is gone (another member's Dissolve after the
      // SNR back-switch, whose decision travels in the estimate of step k-1) still completes
      // the step on the data the others use. When the news arrives then cannot change the run.
      const bool was = mode == msg::Mode::Cooperative;
      become_individual();
      if (was) emit_switch(pr, k, msg::Mode::Cooperative, msg::Mode::Individual, "no longer in the group");
    }
    if (group_ && mode != msg::Mode::Cooperative && k >= coop_start_) start_cooperation(k, pr);
  }

  move = Vec3::Zero();
  if (mode == msg::Mode::Cooperative) {
    if (!cooperative_step(k, force, pr, &move)) return false;
  } else {
    move = seeker_.move(core_.history);
    // Alg. 6.1.4: the Razumikhin condition on the readings that arrived since the last step.
    // strategy.groups: one (the thesis's runs): no request while a peer cooperates.
    bool fired = false;
    for (const Sample& s : fresh_) fired = raz_.push(s.step, s.value) || fired;
    fresh_.clear();
    if (fired && mode == msg::Mode::Individual && !group_ && requests_on_razumikhin()) {
      bool peer_cooperating = false;
      if (core_.cfg.switching.one_group)
        for (const auto& [id, poses] : core_.peers)
          if (const msg::Pose* q = core_.peer_pose_at(id, k - 1))
            peer_cooperating |= q->group_id != 0 || q->mode == msg::Mode::Cooperative;
      if (!peer_cooperating) request_at(k);
    }
  }
  if (ask_again_ && mode == msg::Mode::Individual && !group_) request_at(k);
  ask_again_ = false;
  return true;
}

bool GroupSeeking::cooperative_step(msg::Step k, bool force, Progress& pr, Vec3* move) {
  const msg::AgentId self = core_.cfg.id;
  const msg::GroupId gid = group_->group_id;
  const auto& members = group_->members;
  if (core_.phase == Phase::Gated) {  // A: our measurement of step k-1
    core_.pending.clear();
    core_.share_own_reading(k, gid, nullptr, pr);
    core_.phase = Phase::Measured;
  }
  if (core_.phase == Phase::Measured) {  // B: every member's measurement; the estimator's filter step
    // The members' measurements of step k-1, in member (id) order.
    static const StepMeasurements kNone;
    const StepMeasurements* step_ms = core_.measurements.find(k - 1);
    const StepMeasurements& all = step_ms ? *step_ms : kNone;
    std::vector<msg::Measurement>& have = coop_have_;
    have.clear();
    std::optional<msg::AgentId> lacking;
    for (const msg::AgentId a : members) {
      const msg::Measurement* m = of_agent(all, a);
      if (m && m->group_id == gid)
        have.push_back(*m);
      else if (!lacking)
        lacking = a;
    }
    if (lacking && !force) {
      core_.describe_wait(pr, [&] {
        return "the measurement of step " + std::to_string(k - 1) + " of member " + std::to_string(*lacking);
      });
      return false;
    }
    std::vector<msg::Measurement>& ms = coop_ms_;
    ms.clear();
    bool complete = !lacking;
    for (const auto& m : have) {
      if (m.missing)
        complete = false;
      else
        ms.push_back(m);
    }
    // The SNR back-switch (eq. (99)-(100)), in every member: the prediction made before these
    // readings (the estimate of the previous step at the new positions).
    const auto* prev_entry =
        estimates_[gid].newest_where(k - 1, [](const msg::GroupEstimate& e) { return !e.state.empty(); });
    const msg::GroupEstimate* prev = prev_entry ? &prev_entry->value : nullptr;
    std::vector<strategies::SnrSample>& samples = coop_samples_;
    samples.clear();
    if (prev)
      for (const auto& m : ms)
        samples.push_back({m.agent_id, m.value, strategies::GroupEstimator::predicted_reading(*prev, m.position)});
    // Once per step (phase B can run again, below, when this agent becomes the estimator).
    if (snr_step_ != k - 1) {
      snr_step_ = k - 1;
      snr_back_ = snr_ && snr_->push(k - 1, samples) && core_.cfg.switching.switch_back;
    }
    computed_estimate_ = group_->estimator == self;
    if (group_->estimator == self) {
      adopt_estimator(k, pr);
      msg::GroupEstimate e;
      bool stepped = false;
      if (estimator_ && complete) {
        auto r = estimator_->step(k - 1, ms);
        if (r) {
          e = *r;
          stepped = true;
        } else {
          core_.event(pr, "group_step_skipped",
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
          Vec3 at = core_.pose.position;
          if (const msg::Measurement* m = of_agent(have, a)) at = m->position;
          e.targets.push_back(msg::FormationTarget{a, at});
        }
      }
      e.estimator_id = self;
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
    core_.phase = Phase::Estimated;
  }
  // C: move to our target in the estimate of step k-1.
  const auto& mine = estimates_[gid];
  const msg::GroupEstimate* e = mine.find(k - 1);
  if (!e && group_->estimator == self && !computed_estimate_) {
    // We passed B as a plain member, and the group's view has since made us the estimator (the
    // previous one left before publishing step k-1): compute it ourselves rather than wait.
    core_.phase = Phase::Measured;
    return cooperative_step(k, force, pr, move);
  }
  if (!e && !force) {
    core_.describe_wait(pr, [&] {
      return "the group estimate of step " + std::to_string(k - 1) + " from agent " + std::to_string(group_->estimator);
    });
    return false;
  }
  if (!e && !mine.empty()) e = &mine.newest()->value;
  *move = Vec3::Zero();
  if (e)
    if (const auto t = strategies::GroupEstimator::target_of(*e, self)) *move = *t - core_.pose.position;
  if (e && e->dissolve) {
    const std::string why =
        "SNR back-switch at step " + std::to_string(e->step) + " (beta " + std::to_string(e->snr) + " dB)";
    become_individual();
    emit_switch(pr, k, msg::Mode::Cooperative, msg::Mode::Individual, why);
    pr.out.dissolve = true;
  }
  return true;
}

}  // namespace swarm::agent::detail
