// AgentLogic: the step around the strategies. The core (strategy/core.hpp) keeps what the agent
// knows; the strategy (strategy/strategy.hpp, one class per strategy) decides.
#include "swarm/agent/agent.hpp"

#include <cmath>
#include <stdexcept>

#include "strategy/strategy.hpp"

namespace swarm::agent {

const char* to_string(Strategy s) { return detail::strategy_name(s); }

namespace {
const AgentConfig& checked(const AgentConfig& cfg) {
  if (cfg.dims != 2 && cfg.dims != 3) throw std::invalid_argument("AgentConfig.dims must be 2 or 3");
  if (!(cfg.max_step > 0.0)) throw std::invalid_argument("AgentConfig.max_step must be > 0");
  if (!(cfg.gradient.step > 0.0)) throw std::invalid_argument("gradient step (delta_1) must be > 0");
  if (!(cfg.dt > 0.0)) throw std::invalid_argument("AgentConfig.dt must be > 0");
  if (cfg.agent_count < 1) throw std::invalid_argument("AgentConfig.agent_count must be >= 1");
  return cfg;
}
}  // namespace

AgentLogic::AgentLogic(const AgentConfig& cfg)
    : core_(std::make_unique<detail::AgentCore>(checked(cfg))), strategy_(detail::make_strategy(*core_)) {
  core_->pose.mode = core_->mode;  // the strategy's starting mode
}

AgentLogic::~AgentLogic() = default;
AgentLogic::AgentLogic(AgentLogic&&) noexcept = default;
AgentLogic& AgentLogic::operator=(AgentLogic&&) noexcept = default;

msg::Pose AgentLogic::initial_pose(double time_s) const {
  msg::Pose p = core_->pose;
  p.step = 0;
  p.time_s = time_s;
  return p;
}

void AgentLogic::set_describe_waits(bool on) { core_->describe_waits = on; }
const msg::Pose& AgentLogic::pose() const { return core_->pose; }
const AgentConfig& AgentLogic::config() const { return core_->cfg; }
bool AgentLogic::uses_peers() const { return strategy_->uses_peers(); }
std::optional<Vec3> AgentLogic::last_gradient() const { return strategy_->last_gradient(); }
std::uint32_t AgentLogic::last_n_min() const { return strategy_->last_n_min(); }

// ---- inputs ----

void AgentLogic::on_reading(const msg::Reading& r) {
  const detail::AgentCore& c = *core_;
  if (r.agent_id != c.cfg.id || r.incarnation != c.cfg.incarnation || r.dropped) return;
  if (!std::isfinite(r.value)) return;
  if (!c.history.empty() && r.step <= c.history.back().step) return;  // stale or duplicate
  strategy_->on_reading(r);
}

void AgentLogic::on_peer_pose(const msg::Pose& p) {
  if (p.agent_id == core_->cfg.id) return;
  auto& m = core_->peers[p.agent_id];
  if (!m.empty() && p.incarnation < m.newest()->value.incarnation) return;  // an older life
  if (msg::Pose* slot = m.put(p.step)) *slot = p;
}

void AgentLogic::on_peer_measurement(const msg::Measurement& m) {
  // Kept whatever our group: a member's measurement can arrive before we learn we are a member.
  if (m.group_id == 0) return;
  const auto& window = core_->measurements;
  if (!window.empty() && m.step + detail::AgentCore::kKeepSteps < window.newest()->step) return;
  core_->put_measurement(m);
}

void AgentLogic::on_group_estimate(const msg::GroupEstimate& e) { strategy_->on_group_estimate(e); }

void AgentLogic::on_switch(const msg::SwitchRequest& s) { core_->resolve_request(s); }

void AgentLogic::on_membership(const Membership& m) {
  core_->membership = m;
  strategy_->on_membership(m);
}

void AgentLogic::set_live_peers(std::set<msg::AgentId> peers) {
  detail::AgentCore& c = *core_;
  for (const msg::AgentId p : c.live_peers)
    if (!peers.count(p)) c.gone_peers.insert(p);
  for (const msg::AgentId p : peers) c.gone_peers.erase(p);
  c.live_peers = std::move(peers);
}

void AgentLogic::add_live_peer(msg::AgentId p) {
  core_->live_peers.insert(p);
  core_->gone_peers.erase(p);
}

void AgentLogic::remove_live_peer(msg::AgentId p) {
  if (core_->live_peers.erase(p) > 0) core_->gone_peers.insert(p);
}

// ---- the step ----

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
  detail::AgentCore& c = *core_;
  if (c.step != k) {
    c.step = k;
    c.phase = detail::Phase::Begin;
  } else if (c.phase == detail::Phase::Done) {
    pr.done = true;
    pr.out.pose = c.pose;
    return;
  }
  if (c.phase == detail::Phase::Begin) {
    if (!force && strategy_->uses_peers() && !c.gate(k, strategy_->requested_at(k - 1), pr)) return;
    c.phase = detail::Phase::Gated;
    if (!strategy_->begin(k, force, pr)) return;
  }
  Vec3 move = Vec3::Zero();
  if (!strategy_->step(k, force, pr, move)) return;
  c.finish_step(k, time_s, move, strategy_->pose_group(), pr);
}

StepOutput AgentLogic::act(msg::Step k, double time_s) {
  Progress p;
  advance(k, time_s, true, p);
  return std::move(p.out);
}

}  // namespace swarm::agent
