#include "swarm/driver/agent_driver.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

namespace swarm::driver {

AgentDriver::AgentDriver(const agent::AgentConfig& cfg, const AgentDriverConfig& dc, AgentPort& port)
    : logic_(cfg), dc_(dc), port_(port), peer_flags_(static_cast<std::size_t>(std::max(cfg.agent_count, 1)), 0) {}

void AgentDriver::start(double time_s) { publish_pose(logic_.initial_pose(time_s)); }

AgentDriver::ReadingVerdict AgentDriver::on_reading(const msg::Reading& r) {
  const auto& cfg = logic_.config();
  if (r.agent_id != cfg.id || r.incarnation != cfg.incarnation) return ReadingVerdict::NotOurs;
  if (r.step >= replied_through_) replied_through_ = r.step + 1;
  if (r.dropped) {
    ++drop_markers_;
    return ReadingVerdict::DropMarker;
  }
  if (!std::isfinite(r.value)) return ReadingVerdict::NotFinite;
  if (dc_.lockstep) {
    const auto key = [](const msg::Reading& x) { return std::make_pair(x.deliver_step, x.step); };
    buffered_.insert(std::upper_bound(buffered_.begin(), buffered_.end(), r,
                                      [&](const msg::Reading& a, const msg::Reading& b) { return key(a) < key(b); }),
                     r);
  } else {
    logic_.on_reading(r);
  }
  return ReadingVerdict::Accepted;
}

void AgentDriver::on_clock(msg::Step step, bool stop, const std::string& reason, std::uint32_t live_agents) {
  if (step >= clock_step_) clock_live_ = live_agents;
  clock_step_ = std::max(clock_step_, step);
  if (stop) {
    stop_ = true;
    stop_reason_ = reason;
  }
}

void AgentDriver::on_peer_pose(const msg::Pose& p) {
  if (p.agent_id == logic_.config().id) return;
  logic_.on_peer_pose(p);
  if (p.agent_id >= peer_flags_.size()) peer_flags_.resize(p.agent_id + 1, 0);
  std::uint8_t& f = peer_flags_[p.agent_id];
  if (!(f & kSeen)) ++seen_peers_;
  if (!(f & kLive)) {
    f |= kSeen | kLive;
    logic_.add_live_peer(p.agent_id);
  }
}

void AgentDriver::on_peer_gone(msg::AgentId id) {
  if (id >= peer_flags_.size() || !(peer_flags_[id] & kLive)) return;
  peer_flags_[id] &= static_cast<std::uint8_t>(~kLive);
  logic_.remove_live_peer(id);
}

void AgentDriver::on_peer_measurement(const msg::Measurement& m) {
  if (m.agent_id != logic_.config().id) logic_.on_peer_measurement(m);
}

void AgentDriver::on_group_estimate(const msg::GroupEstimate& e) {
  if (e.estimator_id != logic_.config().id) logic_.on_group_estimate(e);
}

void AgentDriver::on_switch(const msg::SwitchRequest& s) {
  if (s.agent_id != logic_.config().id) logic_.on_switch(s);
}

void AgentDriver::refresh_membership() { logic_.on_membership(port_.membership()); }

bool AgentDriver::poll(double now_s) {
  if (!dc_.lockstep || stop_) {
    refresh_membership();
    return false;
  }
  // Nothing to act on (the step is done, or the clock or the reply has not come): the logic
  // needs no news of the group service until it acts.
  if (!(clock_step_ > acted_ && replied_through_ > acted_)) return false;
  refresh_membership();
  bool any = false;
  // Act at the world's step once the reply to the previous pose is in (or marked lost). An agent
  // that joins a running world (a restart) goes straight to the clock's step.
  while (clock_step_ > acted_ && replied_through_ > acted_) {
    const msg::Step k = pending_ ? *pending_ : (clock_step_ > acted_ + 1 ? clock_step_ : acted_ + 1);
    const bool done = act(k, false, now_s);
    any = any || done || !progress_.out.measurements.empty() || !progress_.out.estimates.empty() ||
          !progress_.out.switches.empty() || progress_.out.help || progress_.out.merge || progress_.out.dissolve;
    if (!done) break;
  }
  return any;
}

void AgentDriver::tick(double now_s) {
  refresh_membership();
  act(acted_ + 1, true, now_s);
}

bool AgentDriver::act(msg::Step k, bool force, double now_s) {
  if (!pending_ || *pending_ != k) {
    // Release the readings delivered before this step (deliver_step < k), oldest first.
    std::size_t used = 0;
    while (used < buffered_.size() && buffered_[used].deliver_step < k) logic_.on_reading(buffered_[used++]);
    buffered_.erase(buffered_.begin(), buffered_.begin() + static_cast<std::ptrdiff_t>(used));
    pending_ = k;
    wait_started_s_ = now_s;
    wait_noticed_ = false;
  }
  const double waited = now_s - wait_started_s_;
  if (!force && waited > 0.5 * dc_.step_timeout_s) {
    force = true;
    ++forced_steps_;
    notices_.push_back({DriverNotice::Kind::Forced, k, waited, waiting_for_});
    msg::Event e;
    e.step = k;
    e.component = "agent";
    e.kind = "step_forced";
    e.detail =
        nlohmann::json{{"agent", logic_.config().id}, {"step", k}, {"waited_s", waited}, {"waiting_for", waiting_for_}}
            .dump();
    port_.publish_event(e);
  }
  if (!force && dc_.lockstep && logic_.uses_peers()) {
    if (std::string unseen = unseen_peers(); !unseen.empty()) {
      waiting_for_ = std::move(unseen);
      if (!wait_noticed_ && waited > 1.0) {
        wait_noticed_ = true;
        notices_.push_back({DriverNotice::Kind::Waiting, k, waited, waiting_for_});
      }
      return false;
    }
  }
  logic_.advance(k, static_cast<double>(k) * dc_.dt, force, progress_);
  route(progress_.out);
  if (!progress_.done) {
    waiting_for_ = progress_.waiting_for;
    if (!wait_noticed_ && waited > 1.0) {
      wait_noticed_ = true;
      notices_.push_back({DriverNotice::Kind::Waiting, k, waited, waiting_for_});
    }
    return false;
  }
  pending_.reset();
  publish_pose(progress_.out.pose);
  acted_ = k;
  return true;
}

std::string AgentDriver::unseen_peers() const {
  if (seen_peers_ + 1 >= clock_live_) return "";
  std::string who;
  for (std::size_t id = 0; id < peer_flags_.size(); ++id)
    if (id != logic_.config().id && !(peer_flags_[id] & kSeen)) who += (who.empty() ? "" : ", ") + std::to_string(id);
  return "a first pose of " + std::to_string(clock_live_ - 1 - seen_peers_) + " more of the world's " +
         std::to_string(clock_live_) + " live agents (not yet heard: " + who + ")";
}

bool AgentDriver::route(agent::StepOutput& out) {
  for (const auto& m : out.measurements) port_.publish_measurement(m);
  for (const auto& e : out.estimates) port_.publish_estimate(e);
  for (const auto& s : out.switches) port_.publish_switch(s);
  for (const auto& e : out.events) port_.publish_event(e);
  if (out.help) port_.request_help(*out.help);
  if (out.dissolve) port_.dissolve("SNR back-switch (Alg. 6.2.1)");
  if (out.merge) port_.request_merge(*out.merge);
  const bool service = out.help || out.dissolve || out.merge;
  if (service) refresh_membership();
  return service;
}

void AgentDriver::publish_pose(msg::Pose p) {
  p.group_id = port_.group_id();
  port_.publish_pose(p);
}

}  // namespace swarm::driver
