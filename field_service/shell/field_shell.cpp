#include "swarm/field/field_shell.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>

#include "swarm/dds/discovery.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/driver/world_driver.hpp"
#include "swarm/faults/schedule.hpp"
#include "swarm/field/world.hpp"
#include "swarm/mission/referee.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/ingress.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::field {
namespace {
using Clock = std::chrono::steady_clock;
using msg::AgentId;
using msg::Step;
using Ms = std::chrono::milliseconds;
constexpr Ms kPumpWait{20};
constexpr std::chrono::microseconds kSpin{300};

struct PendingReply {
  Clock::time_point due;
  msg::Reading reading;
  bool operator>(const PendingReply& o) const { return due > o.due; }
};

std::int64_t system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

struct FieldShell::Impl final : driver::WorldPort {
  Impl(scenario::Scenario s, const FieldShellOptions& opts, std::shared_ptr<spdlog::logger> l)
      : sc(std::move(s)),
        o(opts),
        log(std::move(l)),
        world(sc.world, sc.seed),
        referee(sc.stop, world.field()),
        driver(
            world, referee,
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
    waitset.attach(poses);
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
    if ((sc.clock.lockstep && driver.holds_pending() > 0) || sc.observers.count > 0) {
      // The launcher's word that it acted on a fault planned by step (faults::step_holds), and
      // the agents' word that their writers are matched by the outside observers (agent_observed).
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

  double now_s() const { return std::chrono::duration<double>(Clock::now() - started).count(); }

  // ---- driver::WorldPort ----
  void publish_clock(const msg::Clock& c) override {
    last_clock_sent = Clock::now();
    clock_writer.write(c);
  }
  void send_reading(const msg::Reading& r, double delay_s) override {
    if (delay_s <= 0.0) {
      publish_reading(r);
      return;
    }
    pending.push(PendingReply{
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay_s)), r});
  }
  void publish_target(const msg::TargetState& t) override { targets->write(t); }
  void publish_event(const msg::Event& e) override {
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
  // (The system clock, as DDS stamps it; runtime::wall_seconds() carries a skew fault's offset.)
  double world_time_s() override { return runtime::wall_seconds(); }

  void event(const std::string& kind, Step k, const std::string& detail) {
    msg::Event e;
    e.step = k;
    e.kind = kind;
    e.detail = detail;
    publish_event(e);
  }

  void publish_reading(msg::Reading r) {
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

  void flush_due() {
    const auto now = Clock::now();
    while (!pending.empty() && pending.top().due <= now) {
      msg::Reading r = pending.top().reading;
      pending.pop();
      publish_reading(r);
    }
  }

  void on_pose(const dds::Sample<msg::Pose>& s) {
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

  // The launcher's events of planned step faults release the world's hold at their step; the
  // agents' agent_observed events feed the observers' start-up gate (wait_for_observers).
  void take_control_events() {
    for (auto& e : control_events->take()) {
      if (!e.valid) continue;
      const nlohmann::json d = nlohmann::json::parse(e.data.detail, nullptr, false);
      if (e.data.component == "agent" && e.data.kind == "agent_observed" && d.is_object() && d.contains("agent") &&
          d["agent"].is_number_unsigned()) {
        agents_observed[d["agent"].get<AgentId>()] = {d.value("matched", false), d.value("missing", std::string())};
        continue;
      }
      if (e.data.component != "launcher" || e.data.kind.rfind("fault_", 0) != 0) continue;
      if (d.is_object() && d.value(faults::kHeldKey, false)) driver.release(e.data.step);
    }
  }

  // One pass of I/O: take poses, answer them, publish replies that are due. Waits at most `wait`.
  // A delayed reply is waited for in the waitset until kSpin before it is due and then spun for
  // (at most kSpin of CPU per due time): a waitset timeout wakes 100-400 us late on a busy 2-core
  // machine, the spin a few us.
  void pump(Clock::duration wait) {
    const auto now = Clock::now();
    auto until = now + wait;
    if (!pending.empty()) until = std::min(until, pending.top().due - kSpin);
    if (until > now) waitset.wait(until - now);
    for (auto& s : poses.take()) on_pose(s);
    if (control_events) take_control_events();
    if (!pending.empty() && pending.top().due - Clock::now() <= kSpin)
      while (Clock::now() < pending.top().due) {}
    flush_due();
    // Heartbeat: while the world waits (for agents to appear, or for a slow agent), it repeats
    // the current clock every second so that agents can tell a waiting world from a dead one.
    if (Clock::now() - last_clock_sent > std::chrono::seconds(1)) driver.heartbeat();
  }

  int run() {
    const auto expected = static_cast<std::size_t>(sc.agents.count);
    log->info("world: field {} (dims {}), {} agents expected, {} clock, seed {}", world.field().kind(),
              world.field().dims(), expected, sc.clock.lockstep ? "lock-step" : "wall-clock", sc.seed);
    driver.heartbeat();  // the clock of step 0
    event("world_started", 0, "{}");
    // Start-up: every expected agent announces itself with its step-0 pose.
    const auto start_deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.start_timeout_s));
    while (!runtime::stop_requested() && driver.live_count() < expected && Clock::now() < start_deadline)
      pump(kPumpWait);
    if (runtime::stop_requested()) return finish("interrupted", runtime::kExitInterrupted);
    if (driver.live_count() == 0) {
      log->error("no agent appeared within {:.1f} s", o.start_timeout_s);
      return finish("no_agents", runtime::kExitFailure);
    }
    if (driver.live_count() < expected)
      log->warn("only {} of {} agents appeared within {:.1f} s; starting with those", driver.live_count(), expected,
                o.start_timeout_s);
    log->info("all {} agents present after {:.3f} s", driver.live_count(), now_s());
    if (o.recorder_wait_s > 0.0) wait_for_recorder();
    release_held_readings(std::nullopt);
    if (!runtime::stop_requested() && external_measurements_needed()) wait_for_external_agents();
    if (!runtime::stop_requested() && sc.observers.count > 0) wait_for_observers();
    if (runtime::stop_requested()) return finish("interrupted", runtime::kExitInterrupted);
    driver.begin(now_s());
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
    if (runtime::stop_requested()) return finish("interrupted", runtime::kExitInterrupted);
    return finish(driver.stop_reason(), driver.failed() ? runtime::kExitFailure : runtime::kExitOk);
  }

  // The start-up gate of a recorded run (docs/RECORDING.md): the world's first step waits until the
  // recorder has stored a pose of every agent present (RUN_DIR/recorder.seen.json "poses_from")
  // and one of our clock samples ("clock_from"; the heartbeat publishes one every second) and of
  // our readings for every agent we have answered ("readings_for": one reading writer per agent),
  // and has matched every agent's measurement writer ("measurement_writers_from"), so that a late
  // discovery between the recorder and one agent, or one of our writers, cannot lose that writer's
  // first steps (a writer matched after more steps than its transient-local depth, or at all
  // after the first sample of a volatile topic: an external agent's writers are announced one by
  // one, and the recorder can have its pose writer seconds before its measurement writer). Poses
  // are answered meanwhile. After recorder_wait_s the run goes on, with a warning naming who is
  // unseen.
  void wait_for_recorder() {
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.recorder_wait_s));
    const std::string path = o.run_dir + "/recorder.seen.json";
    std::vector<AgentId> unseen;
    std::set<AgentId> read;
    bool clock_seen = false;
    while (!runtime::stop_requested()) {
      std::set<std::string> seen, measured;
      {
        std::ifstream f(path);
        const nlohmann::json j = f ? nlohmann::json::parse(f, nullptr, false) : nlohmann::json();
        if (j.is_object() && j.contains("poses_from") && j["poses_from"].is_array())
          for (const auto& p : j["poses_from"])
            if (p.is_string()) seen.insert(p.get<std::string>());
        if (j.is_object() && j.contains("clock_from") && j["clock_from"].is_array())
          for (const auto& p : j["clock_from"]) clock_seen = clock_seen || p == "field_service";
        read.clear();
        if (j.is_object() && j.contains("readings_for") && j["readings_for"].is_array())
          for (const auto& a : j["readings_for"])
            if (a.is_number_unsigned()) read.insert(a.get<AgentId>());
        if (j.is_object() && j.contains("measurement_writers_from") && j["measurement_writers_from"].is_array())
          for (const auto& p : j["measurement_writers_from"])
            if (p.is_string()) measured.insert(p.get<std::string>());
      }
      for (const std::string& who : measured)
        if (const auto id = agent_of(who); id && held_for_recorder.count(*id)) {
          release_held_readings(*id);
          log->info(
              "the recorder has matched external agent {}'s measurement writer after {:.3f} s: its readings go out",
              *id, now_s());
        }
      unseen.clear();
      for (const AgentId id : driver.live_agents()) {
        const bool reading_out = driver.answered(id) > 0;  // (a wall-clock drop sends none)
        const std::string who = "agent-" + std::to_string(id);
        if (!seen.count(who) || !measured.count(who) || (reading_out && !read.count(id))) unseen.push_back(id);
      }
      if (unseen.empty() && clock_seen) {
        log->info("the recorder has every agent after {:.3f} s", now_s());
        return;
      }
      if (Clock::now() >= deadline) break;
      pump(kPumpWait);
    }
    if (runtime::stop_requested()) return;
    std::string who;
    for (const AgentId id : unseen) who += (who.empty() ? "" : ", ") + std::to_string(id);
    if (!unseen.empty())
      log->warn(
          "the recorder has not stored a pose of agent(s) {}, or our reading for it, or matched its measurement "
          "writer, after {:.1f} s; the world "
          "starts without waiting longer (their first samples may be missing from the recording)",
          who, o.recorder_wait_s);
    if (!clock_seen)
      log->warn(
          "the recorder has not stored a clock sample of the world after {:.1f} s; the world starts without "
          "waiting longer (its first steps may be missing from the recording)",
          o.recorder_wait_s);
  }

  // A strategy that uses its peers (every one but gradient: agent.hpp, uses_peers) steps on every
  // live agent's measurement: an external agent's measurement writer must be there before the
  // first step, as the swarm's own agents make sure of theirs before their first pose.
  bool external_measurements_needed() const {
    return !sc.agents.external.empty() && sc.strategy.type != scenario::StrategyType::gradient;
  }

  // The readings held for an external agent (all of them with nullopt), published in the order
  // they were answered.
  void release_held_readings(std::optional<AgentId> id) {
    if (id)
      held_for_recorder.erase(*id);
    else
      held_for_recorder.clear();
    std::vector<msg::Reading> out;
    out.swap(held_readings);
    for (const msg::Reading& r : out) publish_reading(r);  // (those still held go back)
  }

  // "agent-N" -> N.
  static std::optional<AgentId> agent_of(const std::string& who) {
    static const std::string prefix = "agent-";
    if (who.rfind(prefix, 0) != 0 || who.size() == prefix.size()) return std::nullopt;
    AgentId id = 0;
    for (std::size_t i = prefix.size(); i < who.size(); ++i) {
      if (who[i] < '0' || who[i] > '9' || id > 100000000u) return std::nullopt;
      id = id * 10 + static_cast<AgentId>(who[i] - '0');
    }
    return id;
  }

  // External agents (scenario agents.external): the world has waited for their first poses with
  // every other agent's; with a strategy that uses peers it waits (up to the start timeout) for
  // their measurement writers too, discovered under their identity ("agent-N").
  void wait_for_external_agents() {
    dds::DomainDiscovery d(participant.get());
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.start_timeout_s));
    std::vector<int> missing;
    while (!runtime::stop_requested()) {
      d.update();
      missing.clear();
      for (const int id : sc.agents.external) {
        const std::string who = "agent-" + std::to_string(id);
        const bool found = std::any_of(d.writers().begin(), d.writers().end(), [&](const auto& w) {
          return w.second.identity == who && w.second.topic == dds::Topic<msg::Measurement>::name;
        });
        if (!found) missing.push_back(id);
      }
      if (missing.empty()) {
        log->info("every external agent's measurement writer is there after {:.3f} s", now_s());
        return;
      }
      if (Clock::now() >= deadline) break;
      pump(kPumpWait);
    }
    if (runtime::stop_requested()) return;
    std::string who;
    for (const int id : missing) who += (who.empty() ? "" : ", ") + std::to_string(id);
    log->warn(
        "no writer of {} announced as agent-N for external agent(s) {} after {:.1f} s; the world starts without "
        "waiting longer (the swarm's agents step without their measurements)",
        dds::Topic<msg::Measurement>::name, who, o.start_timeout_s);
  }

  // The start-up gate for outside observers (scenario observers, swarm run --observers N;
  // docs/INTEROP.md, "Joining from the start"): the world's first step waits until
  //  - N participants that are none of the run's processes (no endpoint of theirs announces a run
  //    identity) are ready for the world: each has a reliable reader of swarm/pose in the default
  //    partition, and each of its readers of a topic this process writes (clock, readings, events,
  //    targets) is matched by our writer of it (dds::observers_status);
  //  - every reader of our clock has acknowledged it (so the observer has matched our writers
  //    too: discovery is not symmetric);
  //  - every agent of the swarm's own has reported, with its agent_observed event, that its
  //    writers have matched the observers and the observers acknowledged its first pose, or that
  //    it gave up and why (each process discovers the observers on its own;
  //    AgentShell::wait_for_observers). External agents (agents.external) are not asked.
  // Poses are answered meanwhile. After observers.timeout_s the run goes on, with a warning naming
  // what is missing.
  void wait_for_observers() {
    const auto want = static_cast<std::size_t>(sc.observers.count);
    dds::DomainDiscovery d(participant.get());
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(sc.observers.timeout_s));
    const double started_s = now_s();
    dds::ObserversStatus st;
    bool acked = false;
    std::vector<AgentId> unreported;
    while (!runtime::stop_requested()) {
      d.update();
      st = dds::observers_status(d, observed_writers(), "the world");
      acked = dds_wait_for_acks(clock_writer.get(), 0) == DDS_RETCODE_OK;
      unreported = agents_unreported();
      if (st.ready.size() >= want && acked && unreported.empty()) {
        observers_waited_s = now_s() - started_s;
        log->info("{} outside observer(s) ready after {:.3f} s (waited {:.3f} s){}", st.ready.size(), now_s(),
                  observers_waited_s, agents_observed_summary());
        warn_unmatched_agents();
        return;
      }
      if (Clock::now() >= deadline) break;
      pump(kPumpWait);
    }
    observers_waited_s = now_s() - started_s;
    if (runtime::stop_requested()) return;
    std::string what;
    for (const auto& [p, lack] : st.not_ready) what += "; participant " + p + ": " + lack;
    if (st.ready.size() >= want && !acked) what += "; a reader of swarm/clock has not acknowledged the world's clock";
    if (st.not_ready.empty() && st.ready.size() < want)
      what += "; no other outside participant is in the domain (is it in domain " +
              std::to_string(dds::default_domain()) + ", with the run's ports? docs/INTEROP.md)";
    for (const AgentId id : unreported)
      what += "; agent " + std::to_string(id) + " has not said whether the observers matched its writers";
    warn_unmatched_agents();
    log->warn(
        "{} of {} outside observer(s) ready after {:.1f} s{}; the world starts without waiting longer (an observer "
        "may miss the first samples)",
        st.ready.size(), want, sc.observers.timeout_s, what);
  }

  // Our writers that observers read (dds::observers_status).
  std::vector<dds::ObservedWriter> observed_writers() const {
    std::vector<dds::ObservedWriter> ours = {{dds::Topic<msg::Clock>::name, "", clock_writer.get()},
                                             {dds::Topic<msg::Event>::name, "", events.get()}};
    if (targets) ours.push_back({dds::Topic<msg::TargetState>::name, "", targets->get()});
    for (const auto& [id, w] : reading_writers)
      ours.push_back({dds::Topic<msg::Reading>::name, dds::agent_partition(id), w->get()});
    return ours;
  }

  // The live agents of the swarm's own (not external) that have not sent agent_observed yet.
  std::vector<AgentId> agents_unreported() const {
    std::vector<AgentId> out;
    for (const AgentId id : driver.live_agents())
      if (!agents_observed.count(id) && std::find(sc.agents.external.begin(), sc.agents.external.end(),
                                                  static_cast<int>(id)) == sc.agents.external.end())
        out.push_back(id);
    return out;
  }

  std::string agents_observed_summary() const {
    std::size_t n = 0;
    for (const auto& [id, r] : agents_observed) n += r.matched ? 1 : 0;
    return fmt::format(", the writers of {} agent(s) matched by them", n);
  }

  // An agent whose own gate gave up (its agent_observed event says what it lacked).
  void warn_unmatched_agents() const {
    for (const auto& [id, r] : agents_observed)
      if (!r.matched)
        log->warn("agent {} started without every observer matched: {} (that observer may miss its first samples)", id,
                  r.missing);
  }

  int finish(const std::string& reason, int code) {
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
    while (driver.live_count() > 0 && Clock::now() < deadline) {
      waitset.wait(Ms(20));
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

  scenario::Scenario sc;
  FieldShellOptions o;
  std::shared_ptr<spdlog::logger> log;
  World world;
  mission::Referee referee;
  driver::WorldDriver driver;
  Clock::time_point started = Clock::now();
  Clock::time_point last_clock_sent{};

  dds::Participant participant;
  dds::Reader<msg::Pose> poses;
  dds::Writer<msg::Clock> clock_writer;
  dds::Writer<msg::Event> events;
  std::optional<dds::Reader<msg::Event>> control_events;  // faults planned by step (lock-step), observers
  dds::Writer<msg::PublisherReport> report;
  std::optional<dds::Writer<msg::TargetState>> targets;
  dds::WaitSet waitset;
  std::map<AgentId, std::unique_ptr<dds::Writer<msg::Reading>>> reading_writers;
  // A recorded run holds an external agent's readings until the recorder has matched that agent's
  // measurement writer (wait_for_recorder): the agent answers each reading with a measurement, and
  // Cyclone's volatile reader never gets what a writer of another vendor wrote before the reader
  // discovered that writer (the sample comes from an unknown writer and is dropped, and the
  // writer's first heartbeat then marks it as history; docs/INTEROP.md, "An external agent").
  std::set<AgentId> held_for_recorder;
  std::vector<msg::Reading> held_readings;
  std::priority_queue<PendingReply, std::vector<PendingReply>, std::greater<>> pending;
  std::uint64_t poses_received = 0, poses_rejected = 0, readings_written = 0, event_seq = 0;
  double observers_waited_s = 0.0;  // the observers' start-up gate (wait_for_observers)
  struct AgentObserved {
    bool matched = false;
    std::string missing;  // what its gate lacked, when it gave up
  };
  std::map<AgentId, AgentObserved> agents_observed;  // the agents' agent_observed events
};

FieldShell::FieldShell(scenario::Scenario sc, const FieldShellOptions& o, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(std::move(sc), o, std::move(log))) {}
FieldShell::~FieldShell() = default;
int FieldShell::run() { return impl_->run(); }

}  // namespace swarm::field
