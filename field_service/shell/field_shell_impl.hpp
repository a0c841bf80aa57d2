#pragma once
// FieldShell::Impl: the field service's endpoints and state, shared by field_shell.cpp (the
// WorldPort, the I/O pump, the step loop and the stop) and startup_gates.cpp (the gates the
// world's first step waits on: the recorder, external agents' measurement writers, outside
// observers).
#include <chrono>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <queue>
#include <set>
#include <string>
#include <vector>

#include "swarm/dds/discovery.hpp"
#include "swarm/dds/listener.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/driver/world_driver.hpp"
#include "swarm/field/field_shell.hpp"
#include "swarm/field/world.hpp"
#include "swarm/mission/referee.hpp"
#include "swarm/runtime/clock.hpp"

namespace swarm::field {

struct FieldShell::Impl final : driver::WorldPort {
  using Clock = std::chrono::steady_clock;
  using Ms = std::chrono::milliseconds;
  using AgentId = msg::AgentId;
  using Step = msg::Step;
  static constexpr Ms kPumpWait{20};
  static constexpr std::chrono::microseconds kSpin{300};
  // How long the 1 s clock repeat waits for the recorder's first clock sample (pump).
  static constexpr std::chrono::seconds kHeldHeartbeatMax{3};

  // A reading that goes out when it is due (an injected latency), earliest first.
  struct PendingReply {
    Clock::time_point due;
    msg::Reading reading;
    bool operator>(const PendingReply& o) const { return due > o.due; }
  };

  Impl(scenario::Scenario s, const FieldShellOptions& opts, std::shared_ptr<spdlog::logger> l);

  double now_s() const { return std::chrono::duration<double>(Clock::now() - started).count(); }

  // ---- driver::WorldPort ----
  void publish_clock(const msg::Clock& c) override;
  void send_reading(const msg::Reading& r, double delay_s) override;
  void publish_target(const msg::TargetState& t) override { targets->write(t); }
  void publish_event(const msg::Event& e) override;
  // (The system clock, as DDS stamps it; runtime::wall_seconds() carries a skew fault's offset.)
  double world_time_s() override { return runtime::wall_seconds(); }

  void event(const std::string& kind, Step k, const std::string& detail);
  void publish_reading(msg::Reading r);
  void flush_due();
  void on_pose(const dds::Sample<msg::Pose>& s);

  // The launcher's events of planned step faults release the world's hold at their step; the
  // agents' agent_observed events feed the observers' start-up gate (wait_for_observers).
  void take_control_events();

  // The critical path (docs/ARCHITECTURE.md, "The critical path"): poses are taken in the thread
  // that delivered them (Cyclone's receive thread, `listener`), answered there, and in lock-step
  // the barrier is polled there, so the reading of a pose and the clock
  // that a step's last pose completes go out without waking this process's main thread. The main
  // thread holds the listener's lock (`held`) except while it waits in pump(); the callback runs
  // under it. Control events (not on a step's critical path) stay on the main thread's wait set.
  void on_data(dds_entity_t reader);
  // Tells the main thread to look now (a pose during start-up, the stop, an earlier due reply).
  void wake() { woken.set(); }

  // One pass of the main thread's timed work: control events, publish replies that are due, the
  // heartbeat. Waits at most `wait` (releasing the lock), or until woken. A delayed reply is waited for until kSpin
  // before it is due and then spun for (at most kSpin of CPU per due time): a timed wait wakes
  // 100-400 us late on a busy 2-core machine, the spin a few us. Rethrows what the callback threw.
  void pump(Clock::duration wait);
  int run();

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
  void wait_for_recorder();
  // What RUN_DIR/recorder.seen.json says the recorder has (empty sets when it is not there yet).
  struct RecorderSeen {
    std::set<std::string> posed, measured, grouped;
    std::set<AgentId> read;
    bool clock = false;  // it has stored a clock sample of ours
  };
  RecorderSeen recorder_seen() const;
  // True once the recorder has stored a clock sample of ours (at once in a run without one):
  // until then the clock's 1 s repeat waits (pump).
  bool recorder_has_clock();
  bool recorder_clock_seen = false;

  // A strategy that uses its peers (every one but gradient: agent.hpp, uses_peers) steps on every
  // live agent's measurement: an external agent's measurement writer must be there before the
  // first step, as the swarm's own agents make sure of theirs before their first pose.
  bool external_measurements_needed() const {
    return !sc.agents.external.empty() && sc.strategy.type != scenario::StrategyType::gradient;
  }

  // The readings held for an external agent (all of them with nullopt), published in the order
  // they were answered.
  void release_held_readings(std::optional<AgentId> id);

  // "agent-N" -> N.
  static std::optional<AgentId> agent_of(const std::string& who);

  // External agents (scenario agents.external): the world has waited for their first poses with
  // every other agent's; with a strategy that uses peers it waits (up to the start timeout) for
  // their measurement writers too, discovered under their identity ("agent-N").
  void wait_for_external_agents();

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
  //    AgentShell::start_observed). External agents (agents.external) are not asked.
  // Poses are answered meanwhile. After observers.timeout_s, or once an agent has said it gave up
  // on them (it waited observers.timeout_s before its first pose), the run goes on, with a warning
  // naming what is missing.
  void wait_for_observers();

  // clock.start: met: the world's first step waits (up to the start timeout, poses answered
  // meanwhile) until every live agent of the swarm's own (not external) has said, with its
  // agent_ready event, that it has seen every other agent's pose; after it, the run goes on with a
  // warning naming the agents that have not.
  void wait_for_agents_met();

  // Our writers that observers read (dds::observers_status).
  std::vector<dds::ObservedWriter> observed_writers() const;

  // The live agents of the swarm's own (not external: scenario agents.external).
  std::vector<AgentId> own_live_agents() const;
  // ... of them, those that have not sent agent_observed yet.
  std::vector<AgentId> agents_unreported() const;

  std::string agents_observed_summary() const;

  // An agent whose own gate gave up (its agent_observed event says what it lacked).
  void warn_unmatched_agents() const;
  int finish(const std::string& reason, int code);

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
  // The stepping itself, in seconds since the start (now_s): from the first step (after every
  // start-up gate) to the stop. `swarm bench` (c) divides the steps by it, as its raw side does.
  std::optional<double> first_step_s, last_step_s;
  struct AgentObserved {
    bool matched = false;
    std::string missing;  // what its gate lacked, when it gave up
  };
  std::map<AgentId, AgentObserved> agents_observed;  // the agents' agent_observed events
  std::set<AgentId> agents_met;                      // the agents' agent_ready events (clock.start: met)
  double met_waited_s = 0.0;                         // wait_for_agents_met

  dds::GuardCondition woken{participant};  // set by the callback: the main thread looks now
  std::exception_ptr listener_error;       // thrown in the callback, rethrown by the main thread
  // After the readers and state above: it goes before them, so no callback runs once they go.
  dds::DataListener listener{[this](dds_entity_t r) { on_data(r); }};
  std::unique_lock<dds::DataListener::Lock> held{listener.lock(), std::defer_lock};  // the main thread's
};

}  // namespace swarm::field
