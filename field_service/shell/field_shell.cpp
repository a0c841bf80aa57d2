// FieldShell: the world's endpoints, the WorldPort of its driver, the I/O pump, the step loop
// (lock-step or wall-clock) and the stop with the process's report. The start-up gates are in
// startup_gates.cpp.
#include "swarm/field/field_shell.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "field_shell_impl.hpp"
#include "swarm/faults/schedule.hpp"
#include "swarm/runtime/ingress.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::field {
namespace {
using msg::AgentId;
using msg::Step;

std::int64_t system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

FieldShell::Impl::Impl(scenario::Scenario s, const FieldShellOptions& opts, std::shared_ptr<spdlog::logger> l)
    : sc(std::move(s)),
      o(opts),
      log(std::move(l)),
      world(sc.world, sc.seed),
      referee(sc.stop, world.field()),
      driver(world, referee,
             {sc.agents.count, sc.clock.lockstep, sc.clock.dt, sc.clock.step_timeout_s, faults::step_holds(sc.faults)},
             *this),
      participant(dds::ParticipantOptions{dds::default_domain(),
                                          {},
                                          {},
                                          "field_service",
                                          static_cast<std::uint32_t>(sc.agents.count),
                                          sc.stop.max_steps}),
      poses(participant),
      clock_writer(participant),
      events(participant),
      report(participant),
      waitset(participant) {
  waitset.attach(woken);
  // The scenario's agents' reading writers now, not at their first reading: discovery (the
  // recorder's, the agents') then runs while the agents start, and the first readings are not
  // left to a late match.
  for (int i = 0; i < sc.agents.count; ++i) {
    const auto id = static_cast<AgentId>(i);
    reading_writers[id] = std::make_unique<dds::Writer<msg::Reading>>(participant, dds::agent_partition(id));
  }
  if (o.recorder_wait_s > 0.0)
    for (const int id : sc.agents.external) held_for_recorder.insert(static_cast<AgentId>(id));
  if (!sc.world.targets.empty()) targets.emplace(participant);  // tracking: the targets' true paths, for the record
  if ((sc.clock.lockstep && driver.holds_pending() > 0) || sc.observers.count > 0 ||
      sc.clock.start == scenario::StartWhen::met) {
    // The launcher's word that it acted on a fault planned by step (faults::step_holds), the
    // agents' word that their writers are matched by the outside observers (agent_observed), and
    // that they have seen every other agent (agent_ready, for clock.start: met).
    control_events.emplace(participant);
    waitset.attach(*control_events);
  }
  runtime::report_rejections(participant, log, [this](const std::string& detail, Step) {
    msg::Event e;
    e.step = driver.step();  // the world's step (the sample's own may be anything)
    e.kind = "sample_rejected";
    e.severity = 1;
    e.detail = detail;
    publish_event(e);
  });
  runtime::set_stop_callback([this](int) { participant.interrupt(); });
}

void FieldShell::Impl::on_data(dds_entity_t reader) {
  // (Under the listener's lock.) After the stop, finish() takes what is left (the agents leaving).
  if (driver.stopped() || listener_error) return;
  try {
    if (reader != poses.get()) return;
    for (auto& s : poses.take()) on_pose(s);
    // Lock-step: the pose that completes the step's barrier sends the next clock from here.
    if (sc.clock.lockstep) driver.poll(now_s());
    // The start-up loop and gates count poses; the stop ends the main loop.
    if (!driver.started() || driver.stopped()) wake();
  } catch (...) {
    // Not through Cyclone's C frames: the main thread rethrows it and the process exits as it
    // would for an error of its own.
    listener_error = std::current_exception();
    wake();
  }
}

void FieldShell::Impl::publish_clock(const msg::Clock& c) {
  last_clock_sent = Clock::now();
  clock_writer.write(c);
}

void FieldShell::Impl::send_reading(const msg::Reading& r, double delay_s) {
  if (delay_s <= 0.0) {
    publish_reading(r);
    return;
  }
  const auto due = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay_s));
  if (pending.empty() || due < pending.top().due) wake();  // the main thread waits for the earliest
  pending.push(PendingReply{due, r});
}

void FieldShell::Impl::publish_event(const msg::Event& e) {
  msg::Event out = e;
  out.source_id = 0;
  out.seq = ++event_seq;
  out.time_s = runtime::wall_seconds();
  out.component = "field_service";
  if (out.kind == "agent_timeout")
    log->warn("an agent was silent for {:.1f} s at step {}: declared dead ({})", sc.clock.step_timeout_s, out.step,
              out.detail);
  events.write(out);
}

void FieldShell::Impl::event(const std::string& kind, Step k, const std::string& detail) {
  msg::Event e;
  e.step = k;
  e.kind = kind;
  e.detail = detail;
  publish_event(e);
}

void FieldShell::Impl::publish_reading(msg::Reading r) {
  if (held_for_recorder.count(r.agent_id)) {  // (wait_for_recorder releases it)
    held_readings.push_back(r);
    return;
  }
  r.delivered_time_s = runtime::wall_seconds();
  auto& w = reading_writers[r.agent_id];
  if (!w) w = std::make_unique<dds::Writer<msg::Reading>>(participant, dds::agent_partition(r.agent_id));
  w->write(r);
  ++readings_written;
  driver.reading_sent(r);
}

void FieldShell::Impl::flush_due() {
  const auto now = Clock::now();
  while (!pending.empty() && pending.top().due <= now) {
    msg::Reading r = pending.top().reading;
    pending.pop();
    publish_reading(r);
  }
}

void FieldShell::Impl::on_pose(const dds::Sample<msg::Pose>& s) {
  if (!s.valid) {
    if (!s.alive && driver.on_agent_gone(s.data.agent_id))
      log->warn("agent {} is gone (its pose writer left or its lease expired)", s.data.agent_id);
    return;
  }
  // A delayed reading is due its delay after the agent published its pose (the DDS source
  // timestamp; the same machine's clock), and counts as taken then: the time the pose spent in
  // transit and in our reader counts toward the delay instead of adding to it.
  const double age_s =
      s.source_timestamp_ns > 0 ? static_cast<double>(system_now_ns() - s.source_timestamp_ns) * 1e-9 : 0.0;
  using V = driver::WorldDriver::PoseVerdict;
  switch (driver.on_pose(s.data, now_s(), age_s)) {
    case V::Answered: ++poses_received; break;
    case V::Rejoined:
      ++poses_received;
      log->info("agent {} is back (incarnation {})", s.data.agent_id, s.data.incarnation);
      break;
    case V::UnknownAgent:
      ++poses_rejected;
      log->warn("ignoring pose from agent {}: the scenario has agents 0..{}", s.data.agent_id, sc.agents.count - 1);
      break;
    case V::NotFinite:
      ++poses_rejected;
      log->warn("ignoring pose of agent {} at step {}: position is not finite", s.data.agent_id, s.data.step);
      break;
    case V::StaleIncarnation:
    case V::Duplicate: break;
  }
}

void FieldShell::Impl::take_control_events() {
  for (auto& e : control_events->take()) {
    if (!e.valid) continue;
    const nlohmann::json d = nlohmann::json::parse(e.data.detail, nullptr, false);
    if (e.data.component == "agent" && e.data.kind == "agent_observed" && d.is_object() && d.contains("agent") &&
        d["agent"].is_number_unsigned()) {
      agents_observed[d["agent"].get<AgentId>()] = {d.value("matched", false), d.value("missing", std::string())};
      continue;
    }
    // (Only an agent's own word counts: its events carry source_id = id + 1.)
    if (e.data.component == "agent" && e.data.kind == "agent_ready" && d.is_object() && d.contains("agent") &&
        d["agent"].is_number_unsigned() && d["agent"].get<std::uint64_t>() + 1 == e.data.source_id) {
      agents_met.insert(d["agent"].get<AgentId>());
      continue;
    }
    if (e.data.component != "launcher" || e.data.kind.rfind("fault_", 0) != 0) continue;
    if (d.is_object() && d.value(faults::kHeldKey, false)) driver.release(e.data.step);
  }
}

void FieldShell::Impl::pump(Clock::duration wait) {
  const auto now = Clock::now();
  auto until = now + wait;
  if (!pending.empty()) until = std::min(until, pending.top().due - kSpin);
  if (until > now) {
    held.unlock();  // (the callback answers poses meanwhile)
    waitset.wait(until - now);
    held.lock();
  }
  woken.take();
  if (control_events) take_control_events();
  if (listener_error) std::rethrow_exception(std::exchange(listener_error, nullptr));
  if (!pending.empty() && pending.top().due - Clock::now() <= kSpin) {
    const auto due = pending.top().due;
    held.unlock();  // (the callback answers poses meanwhile)
    while (Clock::now() < due) {}
    held.lock();
  }
  flush_due();
  // Heartbeat: while the world waits (for agents to appear, or for a slow agent), it repeats
  // the current clock every second so that agents can tell a waiting world from a dead one. In a
  // recorded run, not before the recorder has stored our first clock (at most kHeldHeartbeatMax):
  // the recorder's reader, matched just after that clock was written, usually gets it a second
  // later with Cyclone's periodic heartbeat, and a Cyclone reader that has had no heartbeat from
  // a writer yet drops its data and counts the sample whose datagram brings it the first one
  // among what it must not ask for. The repeat written at that moment was the one clock sample a
  // recording lacked ("1 of N swarm/clock samples from field_service", every such recording kept
  // from the last stops; waiting for the writer's acknowledgements does not help: Cyclone counts
  // a reader as having acknowledged what was written before it matched).
  const auto since = Clock::now() - last_clock_sent;
  if (since > std::chrono::seconds(1) && (since > kHeldHeartbeatMax || recorder_has_clock())) driver.heartbeat();
}

int FieldShell::Impl::run() {
  held.lock();
  struct Release {
    std::unique_lock<dds::DataListener::Lock>& l;
    ~Release() {
      if (l.owns_lock()) l.unlock();
    }
  } release{held};
  const auto expected = static_cast<std::size_t>(sc.agents.count);
  log->info("world: field {} (dims {}), {} agents expected, {} clock, seed {}", world.field().kind(),
            world.field().dims(), expected, sc.clock.lockstep ? "lock-step" : "wall-clock", sc.seed);
  driver.heartbeat();  // the clock of step 0
  event("world_started", 0, "{}");
  // From here on poses are taken where they arrive (on_data). What came before raised no
  // callback: it is taken here.
  listener.attach(poses);
  for (auto& s : poses.take()) on_pose(s);
  // Start-up: every expected agent announces itself with its step-0 pose, which with outside
  // observers it writes once they are matched, or after observers.timeout_s
  // (AgentShell::start_observed): the world waits that much longer.
  const double start_wait_s = o.start_timeout_s + (sc.observers.count > 0 ? sc.observers.timeout_s : 0.0);
  const auto start_deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(start_wait_s));
  while (!runtime::stop_requested() && driver.live_count() < expected && Clock::now() < start_deadline) pump(kPumpWait);
  if (runtime::stop_requested()) return finish("interrupted", runtime::kExitInterrupted);
  if (driver.live_count() == 0) {
    log->error("no agent appeared within {:.1f} s", start_wait_s);
    return finish("no_agents", runtime::kExitFailure);
  }
  if (driver.live_count() < expected)
    log->warn("only {} of {} agents appeared within {:.1f} s; starting with those", driver.live_count(), expected,
              start_wait_s);
  log->info("all {} agents present after {:.3f} s", driver.live_count(), now_s());
  if (!runtime::stop_requested() && sc.clock.start == scenario::StartWhen::met) wait_for_agents_met();
  if (o.recorder_wait_s > 0.0) wait_for_recorder();
  release_held_readings(std::nullopt);
  if (!runtime::stop_requested() && external_measurements_needed()) wait_for_external_agents();
  if (!runtime::stop_requested() && sc.observers.count > 0) wait_for_observers();
  if (runtime::stop_requested()) return finish("interrupted", runtime::kExitInterrupted);
  first_step_s = now_s();
  driver.begin(*first_step_s);
  if (sc.clock.lockstep) {
    while (!runtime::stop_requested() && !driver.stopped()) {
      driver.poll(now_s());
      if (!driver.stopped()) pump(kPumpWait);
    }
  } else {
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / sc.clock.rate_hz));
    auto next = Clock::now();
    while (!runtime::stop_requested() && !driver.stopped()) {
      if (Clock::now() >= next) {
        driver.tick(now_s());
        next += period;
      }
      if (!driver.stopped()) pump(std::max<Clock::duration>(Clock::duration::zero(), next - Clock::now()));
    }
  }
  last_step_s = now_s();
  if (runtime::stop_requested()) return finish("interrupted", runtime::kExitInterrupted);
  return finish(driver.stop_reason(), driver.failed() ? runtime::kExitFailure : runtime::kExitOk);
}

int FieldShell::Impl::finish(const std::string& reason, int code) {
  // No callback from here on (detach waits for a running one, which needs the lock).
  held.unlock();
  listener.detach();
  held.lock();
  // Deliver what is still in flight, then tell everyone to stop.
  while (!pending.empty()) {
    std::this_thread::sleep_until(pending.top().due);
    flush_due();
  }
  const Step k = driver.step();
  driver.publish_stop(reason);
  const mission::Verdict v = driver.judge_now();
  log->info("stop at step {}: {} (closest agent {:.3f} from the source)", k, reason, v.min_distance);
  event("world_stopped", k, nlohmann::json{{"reason", reason}, {"min_distance", v.min_distance}}.dump());
  // Give agents a moment to see the stop before this participant goes away.
  const auto deadline = Clock::now() + std::chrono::seconds(3);
  dds::WaitSet leaving(participant);
  leaving.attach(poses);
  while (driver.live_count() > 0 && Clock::now() < deadline) {
    leaving.wait(Ms(20));
    for (auto& s : poses.take())
      if (!s.valid && !s.alive) driver.on_agent_gone(s.data.agent_id, false);  // leaving: not lost
  }
  if (participant.ingress().rejected() > 0) {
    msg::Event e;
    e.step = k;
    e.kind = "samples_rejected";
    e.severity = 1;
    e.detail = runtime::dump_wire_json(runtime::rejection_summary(participant.ingress()));
    publish_event(e);
  }
  nlohmann::json rep = {
      {"process", "field_service"},
      {"pid", ::getpid()},
      {"steps", k},
      {"reason", reason},
      {"observers_wait_s", observers_waited_s},
      {"met_wait_s", met_waited_s},
      {"stepping", first_step_s && last_step_s
                       ? nlohmann::json{{"first_step_s", *first_step_s}, {"stop_s", *last_step_s}, {"steps", k}}
                       : nlohmann::json(nullptr)},
      {"rss_mb", runtime::rss_mb()},
      {"topics",
       {{"swarm/pose", {{"received", poses_received}, {"rejected", poses_rejected}}},
        {"swarm/reading", {{"written", readings_written}, {"dropped", driver.drops()}}},
        {"swarm/clock", {{"written", clock_writer.written()}}},
        {"swarm/event", {{"written", events.written()}}}}},
  };
  if (targets) rep["topics"]["swarm/target"] = {{"written", targets->written()}};
  rep["rejected"] = runtime::rejections_json(participant.ingress().counts());
  runtime::write_report(o.run_dir, "field_service", rep);
  msg::PublisherReport pr;
  pr.process = "field_service";
  pr.pid = static_cast<std::uint32_t>(::getpid());
  pr.counts = {{"swarm/reading", readings_written, 0, driver.drops()},
               {"swarm/clock", clock_writer.written(), 0, 0},
               {"swarm/pose", 0, poses_received, 0}};
  if (targets) pr.counts.push_back({"swarm/target", targets->written(), 0, 0});
  report.write(pr);
  return code;
}

FieldShell::FieldShell(scenario::Scenario sc, const FieldShellOptions& o, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(std::move(sc), o, std::move(log))) {}
FieldShell::~FieldShell() = default;
int FieldShell::run() { return impl_->run(); }

}  // namespace swarm::field
