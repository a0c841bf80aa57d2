#pragma once
// The world's step driver: the lock-step barrier, the replies to poses and the referee. Pure: no
// DDS, no logging, no clock reads (the caller passes the time). The field service's DDS shell
// (swarm_field_shell) and the in-memory bus (swarm_sim) drive the same WorldDriver through a
// WorldPort (docs/ARCHITECTURE.md, "One path").
//
//   - every pose of a scenario agent is answered by field::World (noise, latency, drops); a
//     reading that has a delay is handed to the port with it (the port holds it and says when it
//     went out: reading_sent); a lock-step drop goes out at once as a marker, a wall-clock one not
//     at all;
//   - lock-step: step k is over when every joined live agent has posed k and its reply is out;
//     an agent silent for clock.step_timeout_s is declared dead (event agent_timeout), a restarted
//     one (a new incarnation) joins the barrier at the next step; then the referee judges the
//     poses of step k and the world stops or publishes the clock of k+1;
//   - lock-step fault holds: a step at which the scenario schedules a fault is over only once
//     the launcher has said it acted on it (release(), from its fault event), or after
//     clock.step_timeout_s (event fault_hold_timeout): a fault "at step 20" happens at step 20,
//     however late the launcher's process is scheduled, not when it next gets the CPU;
//   - wall clock: tick() judges and publishes the next clock on the caller's timer.
// The start-up (waiting for the agents and the recorder) is the shell's: it calls begin() once
// the run may start.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarm/field/world.hpp"
#include "swarm/mission/referee.hpp"

namespace swarm::driver {

class WorldPort {
 public:
  virtual ~WorldPort() = default;
  virtual void publish_clock(const msg::Clock& c) = 0;
  // Send `r` once `delay_s` (>= 0) has passed; call WorldDriver::reading_sent(r) when it is out.
  virtual void send_reading(const msg::Reading& r, double delay_s) = 0;
  virtual void publish_target(const msg::TargetState& t) = 0;
  // kind, step and detail set; the port stamps source, sequence number and time.
  virtual void publish_event(const msg::Event& e) = 0;
  // The world's time as it stamps readings and a wall-clock run's clock (the process: the wall
  // clock; the in-memory bus: the step's time).
  virtual double world_time_s() = 0;
};

struct WorldDriverConfig {
  int agents = 1;  // the scenario's agents: ids 0..agents-1
  bool lockstep = true;
  double dt = 0.1;
  double step_timeout_s = 5.0;
  // Lock-step: the steps at which the world waits for release() (one entry per fault scheduled
  // there; docs/FAULTS.md, "When a fault fires").
  std::vector<msg::Step> holds;
};

class WorldDriver {
 public:
  enum class PoseVerdict { Answered, Rejoined, UnknownAgent, NotFinite, StaleIncarnation, Duplicate };

  WorldDriver(const field::World& world, const mission::Referee& referee, const WorldDriverConfig& c, WorldPort& port);

  // A pose sample. now_s: the caller's monotonic time; age_s: how long the pose has been in
  // transit (counts toward its reading's delay; at most the whole delay).
  PoseVerdict on_pose(const msg::Pose& p, double now_s, double age_s = 0.0);
  // The agent's pose instance is no longer alive (its process died or its lease expired): an
  // event agent_lost, unless `announce` is false (the agents leaving a stopped world). True if
  // it was alive until now.
  bool on_agent_gone(msg::AgentId id, bool announce = true);
  void reading_sent(const msg::Reading& r);
  // The launcher acted on one fault scheduled at `step` (fired it, found it could not, or is
  // waiting for its target): one hold of that step is released.
  void release(msg::Step step);
  // Holds not yet released (for the shell's report).
  std::size_t holds_pending() const;

  // The run starts: the agents present take part in the barrier (step 0 is their start poses).
  void begin(double now_s);
  // Lock-step: as far as the barrier allows (judge, next clock, ...). No-op before begin().
  void poll(double now_s);
  // Wall clock: judge the current step and publish the next clock.
  void tick(double now_s);
  // Publishes the current clock again (the heartbeat of a waiting world, and step 0's clock).
  void heartbeat();
  // Publishes the stop clock, after the shell delivered what is in flight: with the stop's
  // reason once stopped(), else with `reason` (the shell's: interrupted, no_agents).
  void publish_stop(const std::string& reason = "stopped");

  bool started() const { return started_; }
  bool stopped() const { return stop_.has_value(); }
  // Once stopped: the reason (the referee's, or all_agents_lost) and whether it is a failure.
  const std::string& stop_reason() const { return stop_->reason; }
  bool failed() const { return stop_ && stop_->failure; }
  msg::Step step() const { return k_; }
  std::size_t live_count() const;
  std::vector<msg::Pose> live_poses() const;
  std::vector<msg::AgentId> live_agents() const;
  mission::Verdict judge_now() const { return referee_.judge(k_, live_poses()); }
  // Replies out for every pose step < answered(id).
  msg::Step answered(msg::AgentId id) const;
  std::uint64_t poses_answered() const { return poses_; }
  std::uint64_t drops() const { return drops_; }

 private:
  struct AgentState {
    bool present = false;  // has posed (this life or an earlier one)
    std::uint32_t incarnation = 0;
    bool alive = true;
    bool joined = false;  // takes part in the lock-step barrier
    msg::Step last_pose_step = 0;
    msg::Pose last_pose;
    double last_heard_s = 0.0;
    msg::Step answered = 0;  // replies out for every pose step < this
  };
  struct Stop {
    std::string reason;
    bool failure = false;
  };
  void answer(const msg::Pose& p, double age_s);
  bool step_done(msg::Step k, double now_s);
  void publish_clock(msg::Step k, bool stop, const std::string& reason);
  void publish_targets(msg::Step k);
  // live_poses() into scratch_ (the judge of every step reuses its storage).
  const std::vector<msg::Pose>& live_poses_scratch();
  void event(const std::string& kind, msg::Step k, const std::string& detail);
  // Judges step k_; stops, or publishes the clock of k_ + 1.
  void judge_and_advance(double now_s);

  const field::World& world_;
  const mission::Referee& referee_;
  WorldDriverConfig c_;
  WorldPort& port_;
  std::vector<AgentState> agents_;  // by id (0..agents-1)
  bool started_ = false;
  bool step0_done_ = false;
  msg::Step k_ = 0;
  double step_started_s_ = 0.0;
  std::optional<Stop> stop_;
  std::uint64_t poses_ = 0, drops_ = 0;
  std::vector<msg::Pose> scratch_;
  std::map<msg::Step, std::size_t> holds_;  // step -> holds not yet released
};

}  // namespace swarm::driver
