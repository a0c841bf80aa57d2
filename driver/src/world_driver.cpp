#include "swarm/driver/world_driver.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

namespace swarm::driver {

WorldDriver::WorldDriver(const field::World& world, const mission::Referee& referee, const WorldDriverConfig& c,
                         WorldPort& port)
    : world_(world), referee_(referee), c_(c), port_(port), agents_(static_cast<std::size_t>(std::max(c.agents, 0))) {
  if (c_.lockstep)
    for (const msg::Step s : c_.holds) ++holds_[s];
}

void WorldDriver::release(msg::Step step) {
  const auto it = holds_.find(step);
  if (it == holds_.end()) return;
  if (--it->second == 0) holds_.erase(it);
}

std::size_t WorldDriver::holds_pending() const {
  std::size_t n = 0;
  for (const auto& [step, count] : holds_) n += count;
  return n;
}

WorldDriver::PoseVerdict WorldDriver::on_pose(const msg::Pose& p, double now_s, double age_s) {
  const msg::AgentId id = p.agent_id;
  if (id >= static_cast<msg::AgentId>(c_.agents)) return PoseVerdict::UnknownAgent;
  if (!p.position.allFinite()) return PoseVerdict::NotFinite;
  AgentState& a = agents_[id];
  const bool fresh = !a.present;
  if (!fresh && p.incarnation < a.incarnation) return PoseVerdict::StaleIncarnation;
  if (!fresh && p.incarnation == a.incarnation && a.alive && p.step <= a.last_pose_step && a.last_pose_step > 0)
    return PoseVerdict::Duplicate;
  PoseVerdict verdict = PoseVerdict::Answered;
  if (fresh || p.incarnation != a.incarnation || !a.alive) {
    if (!fresh) {
      verdict = PoseVerdict::Rejoined;
      event("agent_joined", k_, nlohmann::json{{"agent", id}, {"incarnation", p.incarnation}}.dump());
    }
    a = AgentState{};
    a.present = true;
    a.incarnation = p.incarnation;
    a.joined = false;  // joins the barrier from the next step
    a.answered = 0;
  }
  a.alive = true;
  a.last_pose_step = p.step;
  a.last_pose = p;
  a.last_heard_s = now_s;
  ++poses_;
  answer(p, age_s);
  return verdict;
}

void WorldDriver::answer(const msg::Pose& p, double age_s) {
  const field::Answer ans = world_.answer(p, port_.world_time_s());
  const double delay_s = ans.delay_ms / 1000.0;
  const double age = std::clamp(age_s, 0.0, delay_s);
  msg::Reading r = ans.reading;
  r.incarnation = p.incarnation;
  r.taken_time_s -= age;
  if (ans.dropped) {
    ++drops_;
    if (!c_.lockstep) return;  // lost: never delivered
    // Lock-step: a marker tells the agent its reading was lost, so that the barrier does not
    // wait for it and the run stays reproducible. The agent's logic never sees it.
    r.dropped = true;
    port_.send_reading(r, 0.0);
    return;
  }
  port_.send_reading(r, std::max(0.0, delay_s - age));
}

void WorldDriver::reading_sent(const msg::Reading& r) {
  if (r.agent_id >= agents_.size()) return;
  auto& a = agents_[r.agent_id].answered;
  a = std::max(a, r.step + 1);
}

bool WorldDriver::on_agent_gone(msg::AgentId id, bool announce) {
  if (id >= agents_.size() || !agents_[id].present || !agents_[id].alive) return false;
  agents_[id].alive = false;
  if (announce) event("agent_lost", k_, nlohmann::json{{"agent", id}}.dump());
  return true;
}

std::size_t WorldDriver::live_count() const {
  return static_cast<std::size_t>(
      std::count_if(agents_.begin(), agents_.end(), [](const AgentState& a) { return a.present && a.alive; }));
}

std::vector<msg::Pose> WorldDriver::live_poses() const {
  std::vector<msg::Pose> out;
  for (const auto& a : agents_)
    if (a.present && a.alive) out.push_back(a.last_pose);
  return out;
}

const std::vector<msg::Pose>& WorldDriver::live_poses_scratch() {
  scratch_.clear();
  for (const auto& a : agents_)
    if (a.present && a.alive) scratch_.push_back(a.last_pose);
  return scratch_;
}

std::vector<msg::AgentId> WorldDriver::live_agents() const {
  std::vector<msg::AgentId> out;
  for (std::size_t id = 0; id < agents_.size(); ++id)
    if (agents_[id].present && agents_[id].alive) out.push_back(static_cast<msg::AgentId>(id));
  return out;
}

msg::Step WorldDriver::answered(msg::AgentId id) const { return id < agents_.size() ? agents_[id].answered : 0; }

void WorldDriver::begin(double now_s) {
  for (auto& a : agents_) {
    a.joined = a.present && a.alive;
    a.last_heard_s = now_s;  // the step timeout counts from the start, not from step 0
  }
  started_ = true;
  step_started_s_ = now_s;
  if (!c_.lockstep) publish_targets(0);
}

bool WorldDriver::step_done(msg::Step k, double now_s) {
  bool done = true;
  for (std::size_t id = 0; id < agents_.size(); ++id) {
    AgentState& a = agents_[id];
    if (!a.present || !a.alive || !a.joined) continue;
    const bool posed = a.last_pose_step >= k;
    const bool replied = a.answered > k;
    if (posed && replied) continue;
    // Silent since its last pose or since this step's clock, whichever is later: a step that
    // waited for a dead agent must not count against the live ones.
    if (!posed && now_s - std::max(a.last_heard_s, step_started_s_) > c_.step_timeout_s) {
      a.alive = false;
      event("agent_timeout", k, nlohmann::json{{"agent", id}, {"timeout_s", c_.step_timeout_s}}.dump());
      continue;
    }
    done = false;
  }
  if (const auto h = holds_.find(k); done && h != holds_.end()) {
    if (now_s - step_started_s_ <= c_.step_timeout_s) return false;
    event("fault_hold_timeout", k,
          nlohmann::json{{"step", k}, {"unreleased", h->second}, {"timeout_s", c_.step_timeout_s}}.dump());
    holds_.erase(h);
  }
  return done;
}

void WorldDriver::poll(double now_s) {
  if (!started_ || stop_ || !c_.lockstep) return;
  for (;;) {
    if (!step_done(k_, now_s)) return;
    if (!step0_done_) {
      step0_done_ = true;
      publish_targets(0);  // every agent (and the recorder) is here now
    }
    judge_and_advance(now_s);
    if (stop_) return;
  }
}

void WorldDriver::tick(double now_s) {
  if (!started_ || stop_) return;
  judge_and_advance(now_s);
}

void WorldDriver::judge_and_advance(double now_s) {
  if (live_count() == 0) {
    stop_ = Stop{"all_agents_lost", true};
    return;
  }
  const mission::Verdict v = referee_.judge(k_, live_poses_scratch());
  if (v.stop) {
    stop_ = Stop{v.reason, false};
    return;
  }
  ++k_;
  for (auto& a : agents_) a.joined = a.joined || (a.present && a.alive);  // returning agents join
  publish_clock(k_, false, "");
  publish_targets(k_);
  step_started_s_ = now_s;
}

void WorldDriver::heartbeat() { publish_clock(k_, false, ""); }

void WorldDriver::publish_stop(const std::string& reason) { publish_clock(k_, true, stop_ ? stop_->reason : reason); }

void WorldDriver::publish_clock(msg::Step k, bool stop, const std::string& reason) {
  msg::Clock c;
  c.world_id = 0;
  c.step = k;
  c.dt = c_.dt;
  c.time_s = c_.lockstep ? static_cast<double>(k) * c_.dt : port_.world_time_s();
  c.live_agents = static_cast<std::uint32_t>(live_count());
  c.lockstep = c_.lockstep;
  c.stop = stop;
  c.reason = reason;
  port_.publish_clock(c);
}

void WorldDriver::publish_targets(msg::Step k) {
  for (const auto& t : world_.targets_at(k)) port_.publish_target(t);
}

void WorldDriver::event(const std::string& kind, msg::Step k, const std::string& detail) {
  msg::Event e;
  e.source_id = 0;
  e.step = k;
  e.component = "field_service";
  e.kind = kind;
  e.detail = detail;
  port_.publish_event(e);
}

}  // namespace swarm::driver
