// AgentShell: the agent's step loop over DDS (its inputs, the wall-clock timer, losing the
// world), its AgentPort (what the driver publishes) and its stop with the process's report. The
// start-up gates are in agent_startup.cpp, the endpoints in agent_endpoints.hpp.
#include "swarm/agent/agent_shell.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "agent_endpoints.hpp"
#include "swarm/agent/from_scenario.hpp"
#include "swarm/agent/membership.hpp"
#include "swarm/dds/discovery.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/ingress.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::agent {
namespace {
using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxTrajectory = 20000;

AgentConfig config_of(const scenario::Scenario& sc, const AgentShellOptions& o) {
  AgentConfig c = config_from_scenario(sc, o.id, o.incarnation);
  if (o.start_at) c.start = *o.start_at;
  return c;
}

}  // namespace

dds::Participant participant_of(const scenario::Scenario& sc, const AgentShellOptions& o) {
  const dds::ParticipantOptions po{
      dds::default_domain(), {}, {}, "agent-" + std::to_string(o.id), static_cast<std::uint32_t>(sc.agents.count),
      sc.stop.max_steps};
  if (o.host) return dds::Participant(*o.host, po);
  return dds::Participant(po);
}

AgentShell::AgentShell(const scenario::Scenario& sc, const AgentShellOptions& o, std::shared_ptr<spdlog::logger> log)
    : sc_(sc), o_(o), log_(std::move(log)) {
  const AgentConfig cfg = config_of(sc, o);
  driver_.emplace(cfg, driver::AgentDriverConfig{sc.clock.lockstep, sc.clock.dt, sc.clock.step_timeout_s},
                  static_cast<driver::AgentPort&>(*this));
  const bool peers = driver_->logic().uses_peers();
  dds_ = std::make_unique<Endpoints>(sc, o, cfg, peers, log_);
  runtime::report_rejections(dds_->participant, log_,
                             [this](const std::string& detail, msg::Step) { event("sample_rejected", detail, 1); });
  dds_->groups.on_event([this](const groups::GroupEvent& e) {
    if (e.kind == groups::GroupEvent::Kind::Refused) {
      ++refused_;
      refusal_ = e.reason;
    }
    event(std::string("group_") + groups::to_string(e.kind), nlohmann::json{{"agent", o_.id},
                                                                            {"group", e.group_id},
                                                                            {"epoch", e.epoch},
                                                                            {"members", e.members},
                                                                            {"subjects", e.subjects},
                                                                            {"n_min", e.n_min},
                                                                            {"reason", e.reason}}
                                                                 .dump());
  });
  // (A pack's stop callback wakes all its agents.)
  if (!o_.host) runtime::set_stop_callback([this](int) { interrupt(); });
}

AgentShell::~AgentShell() {
  // Before the driver and the endpoints go: no callback runs once detach() has returned.
  if (dds_ && dds_->listener) dds_->listener->detach();
}

void AgentShell::interrupt() { dds_->participant.interrupt(); }

bool AgentShell::halted() {
  while (halt_.load() == static_cast<int>(Halt::Pause) && !runtime::stop_requested())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return halt_.load() == static_cast<int>(Halt::Kill);
}

double AgentShell::now_s() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

// The listener's callback, under the listener's lock: in the thread that delivered a reading or
// the clock, or in run()'s as it lets go of the lock (dds::DataListener).
void AgentShell::on_inputs() {
  // A paused or killed agent of a pack takes nothing here (run() takes what waited, once it
  // runs); after a failure, nothing more.
  if (halt_.load() != static_cast<int>(Halt::Run) || failure_) return;
  try {
    take_inputs();
    if (driver_->stop_requested()) {
      interrupt();  // run() ends the loop
    } else if (sc_.clock.lockstep) {
      // The step the inputs complete is acted here: its pose goes out from this thread.
      driver_->poll(now_s());
    }
  } catch (...) {
    // Not into Cyclone's receive thread: run() throws it.
    failure_ = std::current_exception();
    interrupt();
  }
}

int AgentShell::run() {
  const auto& cfg = driver_->logic().config();
  log_->info("agent {} (incarnation {}) runs '{}' from ({:.3f}, {:.3f}, {:.3f})", cfg.id, cfg.incarnation,
             to_string(cfg.strategy), cfg.start.x(), cfg.start.y(), cfg.start.z());
  if (!wait_for_peers() || !wait_for_recorder() || !wait_for_readers_in_step()) {
    if (halted()) return kHalted;
    reason_ = "interrupted";
    finish();
    return runtime::kExitInterrupted;
  }
  if (!start_observed()) {  // the step-0 pose, with the observers' gate around it
    if (halted()) return kHalted;
    reason_ = "interrupted";
    finish();
    return runtime::kExitInterrupted;
  }
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / sc_.clock.rate_hz));
  // Wall clock: the agent's own timer, started by the world's first step.
  std::optional<Clock::time_point> next_tick;
  // From here the listener takes the step's inputs; this thread does what time drives (the group
  // service, the wall-clock timer, losing the world, a forced step, the notices, the stop) and
  // waits on the group service's readers without holding the listener's lock.
  dds_->gates.reset();
  auto& listener = dds_->listener.emplace([this](dds_entity_t) { on_inputs(); });
  {
    const std::lock_guard<dds::DataListener::Lock> held(listener.lock());
    last_world_heard_ = Clock::now();
    listener.attach(dds_->readings);
    listener.attach(dds_->clock);
    on_inputs();  // what arrived before the listener raises no callback
  }
  struct Detach {  // on every way out of the loop (never holding the lock); idempotent
    dds::DataListener& l;
    ~Detach() { l.detach(); }
  } detach{listener};
  int rc = runtime::kExitOk;
  while (true) {
    if (halted()) return kHalted;
    if (runtime::stop_requested()) {
      rc = runtime::kExitInterrupted;
      reason_ = "interrupted";
      break;
    }
    // At most 25 ms: the group protocol ticks at least every heartbeat_interval_s / 2. (Until
    // the world's first step there is no tick to wake for.)
    const Clock::duration cap = std::chrono::milliseconds(25);
    dds_->loop_waitset.wait(std::chrono::nanoseconds(
        next_tick ? std::clamp<Clock::duration>(*next_tick - Clock::now(), Clock::duration::zero(), cap) : cap));
    const std::lock_guard<dds::DataListener::Lock> held(listener.lock());
    if (failure_) std::rethrow_exception(failure_);
    // (The listener takes the inputs as they come; this also takes what waited while paused.)
    take_inputs();
    // Stamped with the world's step (common to all agents, also in wall-clock mode, where each
    // agent's own step count runs on its own timer).
    dds_->groups.poll(runtime::wall_seconds(), std::max(driver_->clock_step(), driver_->acted()));
    if (driver_->stop_requested()) {
      reason_ = driver_->stop_reason();
      break;
    }
    if (world_lost()) {
      log_->error("lost the field service: no clock for {:.1f} s{}", world_allowance_s(),
                  driver_->clock_step() > 0 ? "" : " before the world's first step");
      rc = runtime::kExitLostWorld;
      reason_ = "lost_world";
      break;
    }
    if (sc_.clock.lockstep) {
      driver_->poll(now_s());  // a step the group service's view completes, or a forced one
    } else if (driver_->clock_step() > 0) {
      driver_->refresh_membership();
      const auto now = Clock::now();
      if (!next_tick) next_tick = now;
      if (now >= *next_tick) {
        driver_->tick(now_s());
        // A step more than a period late is not caught up on with a burst of steps (that would
        // flood the world and the peers exactly when the machine is short of time): the timer
        // starts again from now.
        *next_tick += period;
        if (now - *next_tick > period) {
          ++late_steps_;
          *next_tick = now + period;
        }
      }
    }
    log_notices();
    // Scripted request for help (--request-help STEP:NMIN, for tests and fault runs); the
    // switching strategy asks through its logic.
    if (o_.scripted && !requested_ && driver_->acted() >= o_.scripted->step) {
      requested_ = true;
      dds_->groups.request_help(o_.scripted->n_min, runtime::wall_seconds(),
                                fmt::format("scripted --request-help {}:{}", o_.scripted->step, o_.scripted->n_min));
    }
  }
  listener.detach();  // before the report, which reads what the callbacks write
  finish();
  return rc;
}

void AgentShell::log_notices() {
  for (const auto& n : driver_->take_notices()) {
    if (n.kind == driver::DriverNotice::Kind::Forced)
      log_->warn("step {}: gave up waiting after {:.1f} s for {}; acting on what has arrived", n.step, n.waited_s,
                 n.waiting_for);
    else
      log_->info("step {}: waiting for {}", n.step, n.waiting_for);
  }
}

void AgentShell::take_inputs() {
  for (auto& s : dds_->readings.take()) {
    if (!s.valid) continue;
    const auto v = driver_->on_reading(s.data);
    if (v == driver::AgentDriver::ReadingVerdict::NotFinite) {
      ++dds_->readings_rejected;
      log_->warn("ignoring a reading with a non-finite value at step {}", s.data.step);
    } else if (v == driver::AgentDriver::ReadingVerdict::NotOurs) {
      ++dds_->readings_rejected;
    }
  }
  for (auto& s : dds_->clock.take()) {
    if (!s.valid) {
      if (!s.alive) world_gone_since_ = Clock::now();
      continue;
    }
    last_world_heard_ = Clock::now();
    world_gone_since_.reset();
    driver_->on_clock(s.data.step, s.data.stop, s.data.reason, s.data.live_agents);
  }
  const double wall = runtime::wall_seconds();
  for (auto& s : dds_->peer_poses.take()) {
    dds_->groups.on_pose_sample(s, wall);
    if (!s.valid) {
      // A peer whose pose instance is no longer alive (its process died or left).
      if (!s.alive) driver_->on_peer_gone(s.data.agent_id);
      continue;
    }
    driver_->on_peer_pose(s.data);
  }
  if (dds_->coop) {
    for (auto& s : dds_->coop->measurements.take())
      if (s.valid) driver_->on_peer_measurement(s.data);
    for (auto& s : dds_->coop->estimates.take())
      if (s.valid) driver_->on_group_estimate(s.data);
    for (auto& s : dds_->coop->switches.take())
      if (s.valid) driver_->on_switch(s.data);
  }
  if (!ready_reported_ && driver_->seen_peers() + 1 >= static_cast<std::size_t>(sc_.agents.count)) {
    ready_reported_ = true;
    ready_s_ = now_s();
    event("agent_ready", nlohmann::json{{"agent", o_.id}, {"ready_s", ready_s_}}.dump());
    log_->info("matched all {} peers after {:.3f} s", driver_->seen_peers(), ready_s_);
  }
}

// How long the field service may be silent (or its clock writer gone) before the agent gives
// up. Until the world's first step: the whole start-up of the swarm (the world waits up to its
// start timeout for every agent's first pose, and in a run of a hundred processes discovery
// traffic can hold up the clock's once-a-second repeats, or a peer's lease, for seconds). From
// the first step on: world_timeout_s, and 1 s after the clock writer left.
double AgentShell::world_allowance_s() const {
  return driver_->clock_step() > 0 ? o_.world_timeout_s : std::max(o_.world_timeout_s, 90.0);
}

bool AgentShell::world_lost() const {
  const auto allowance = std::chrono::duration<double>(world_allowance_s());
  if (world_gone_since_ &&
      Clock::now() - *world_gone_since_ > (driver_->clock_step() > 0 ? std::chrono::duration<double>(1.0) : allowance))
    return true;
  return Clock::now() - last_world_heard_ > allowance;
}

// ---- driver::AgentPort ----

void AgentShell::publish_pose(const msg::Pose& p) {
  dds_->groups.on_own_pose(p, runtime::wall_seconds());
  dds_->pose_writer.write(p);
  if (trajectory_.size() < kMaxTrajectory) trajectory_.push_back({p.position.x(), p.position.y(), p.position.z()});
}

void AgentShell::publish_measurement(const msg::Measurement& m) { dds_->measurement_writer.write(m); }

void AgentShell::publish_estimate(const msg::GroupEstimate& e) {
  if (!dds_->coop) throw std::logic_error("a gradient agent produced a group estimate");
  dds_->coop->estimate_writer.write(e);
}

void AgentShell::publish_switch(const msg::SwitchRequest& s) {
  if (!dds_->coop) throw std::logic_error("a gradient agent produced a switch");
  dds_->coop->switch_writer.write(s);
  log_->info("switch at step {}: {} -> {} ({})", s.step, msg::to_string(s.from), msg::to_string(s.to), s.reason);
}

void AgentShell::publish_event(const msg::Event& e) {
  msg::Event out = e;
  out.source_id = o_.id + 1;  // 0 is the field service
  out.seq = ++event_seq_;
  out.time_s = runtime::wall_seconds();
  out.component = "agent";
  dds_->events.write(out);
}

void AgentShell::event(const std::string& kind, const std::string& detail, std::int32_t severity) {
  msg::Event e;
  e.step = driver_ ? driver_->acted() : 0;
  e.kind = kind;
  e.detail = detail;
  e.severity = severity;
  publish_event(e);
}

void AgentShell::request_help(const agent::HelpRequest& h) {
  dds_->groups.request_help(h.n_min, runtime::wall_seconds(), h.reason, h.candidates);
}

void AgentShell::dissolve(const std::string& reason) { dds_->groups.dissolve(runtime::wall_seconds(), reason); }

void AgentShell::request_merge(const agent::MergeRequest& m) {
  dds_->groups.request_merge(m.other_group, m.other_leader, runtime::wall_seconds(), m.reason);
}

const agent::Membership& AgentShell::membership() {
  assign_membership(membership_, dds_->groups.member(), refused_, refusal_);
  return membership_;
}

msg::GroupId AgentShell::group_id() { return dds_->groups.group_id(); }

// ---- the end ----

void AgentShell::finish() {
  const auto& logic = driver_->logic();
  const auto& cfg = logic.config();
  const msg::Pose& p = logic.pose();
  const msg::Step acted = driver_->acted();
  log_->info("agent {} ends at step {} ({}) at ({:.3f}, {:.3f}, {:.3f})", cfg.id, acted, reason_, p.position.x(),
             p.position.y(), p.position.z());
  const std::string name = "agent-" + std::to_string(cfg.id);
  auto& d = *dds_;
  const auto& coop = d.coop;
  if (d.participant.ingress().rejected() > 0)  // (before the event count below)
    event("samples_rejected", runtime::dump_wire_json(runtime::rejection_summary(d.participant.ingress())), 1);
  nlohmann::json topics = {
      {"swarm/pose", {{"written", d.pose_writer.written()}, {"received", 0}}},
      {"swarm/measurement",
       {{"written", d.measurement_writer.written()}, {"received", coop ? coop->measurements.received() : 0}}},
      {"swarm/group/estimate",
       {{"written", coop ? coop->estimate_writer.written() : 0}, {"received", coop ? coop->estimates.received() : 0}}},
      {"swarm/switch",
       {{"written", coop ? coop->switch_writer.written() : 0}, {"received", coop ? coop->switches.received() : 0}}},
      {"swarm/reading",
       {{"received", d.readings.received()}, {"dropped", driver_->drop_markers()}, {"rejected", d.readings_rejected}}},
      {"swarm/clock", {{"received", d.clock.received()}}},
      {"swarm/event", {{"written", d.events.written() + 1}}}};
  topics.update(d.groups.topics_report());
  topics[d.peer_poses.topic()]["received"] = d.peer_poses.received();
  nlohmann::json rep = {
      {"process", name},
      {"agent", cfg.id},
      {"pid", ::getpid()},
      {"steps", acted},
      {"reason", reason_},
      {"final_position", {p.position.x(), p.position.y(), p.position.z()}},
      {"trajectory", trajectory_},  // position at every step from 0 (at most kMaxTrajectory)
      {"mode", msg::to_string(p.mode)},
      {"strategy", to_string(cfg.strategy)},
      {"forced_steps", driver_->forced_steps()},
      {"late_steps", late_steps_},
      {"n_min", logic.last_n_min()},
      {"ready_s", ready_reported_ ? nlohmann::json(ready_s_) : nlohmann::json(nullptr)},
      {"observers_wait_s", observers_wait_s_},
      {"rss_mb", runtime::rss_mb() / static_cast<double>(o_.pack_size)},  // (pack mode: the process's share per agent)
      {"process_rss_mb", runtime::rss_mb()},
      {"agents_in_process", o_.pack_size},
      {"topics", topics},
      {"groups", d.groups.groups_report(runtime::wall_seconds())},
      {"rejected", runtime::rejections_json(d.participant.ingress().counts())},
  };
  runtime::write_report(o_.run_dir, name, rep);
  msg::PublisherReport pr;
  pr.process = name;
  pr.pid = static_cast<std::uint32_t>(::getpid());
  pr.counts = {{"swarm/pose", d.pose_writer.written(), logic.uses_peers() ? d.peer_poses.received() : 0, 0},
               {"swarm/measurement", d.measurement_writer.written(), 0, 0},
               {"swarm/reading", 0, d.readings.received(), driver_->drop_markers()},
               {"swarm/group/msg", d.groups.messages_written(), d.groups.messages_received(), 0}};
  d.report.write(pr);
  event("agent_stopped", nlohmann::json{{"agent", cfg.id}, {"reason", reason_}}.dump());
}

}  // namespace swarm::agent
