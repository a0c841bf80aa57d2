#pragma once
// The agent's step driver: everything between an agent's logic (AgentLogic) and its transport
// that decides what happens when. Pure: no DDS, no logging, no clock reads (the caller passes the
// time). The DDS shell (swarm_agent_shell, one per agent process) and the in-memory bus
// (swarm_sim) both drive the same AgentDriver through an AgentPort, so a seed gives one result
// on both paths (docs/ARCHITECTURE.md, "One path").
//
// What it does:
//   - readings: its own only; in lock-step they are buffered and released to the logic in
//     (deliver_step, step) order once the step about to be acted is past their deliver_step;
//     in wall-clock mode they go to the logic at once. A lock-step drop marker only counts.
//   - lock-step: it acts step k once the world's clock says k and the reply to its pose k-1 is in;
//     a step that waits for its peers' data is advanced again on every poll, and forced (acted on
//     what has arrived, event `step_forced`) after half of clock.step_timeout_s of waiting;
//   - wall clock: tick() acts one step on the agent's own timer, never waiting;
//   - it routes what each step publishes (pose, measurements, estimates, switches, events) and
//     what it asks of the group-formation service (help, dissolve, merge) to the port.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarm/agent/agent.hpp"

namespace swarm::driver {

// An agent's transport and group-formation service, as its driver sees them. Implemented over
// DDS by the agent process's shell and over the in-memory bus by swarm_sim.
class AgentPort {
 public:
  virtual ~AgentPort() = default;
  virtual void publish_pose(const msg::Pose& p) = 0;
  virtual void publish_measurement(const msg::Measurement& m) = 0;
  virtual void publish_estimate(const msg::GroupEstimate& e) = 0;
  virtual void publish_switch(const msg::SwitchRequest& s) = 0;
  // kind, detail and step set; the port stamps its source, sequence number and time.
  virtual void publish_event(const msg::Event& e) = 0;
  // The group-formation service beside the agent (groups::GroupMember).
  virtual void request_help(const agent::HelpRequest& h) = 0;
  virtual void dissolve(const std::string& reason) = 0;
  virtual void request_merge(const agent::MergeRequest& m) = 0;
  // The service's current view of this agent (storage owned by the port).
  virtual const agent::Membership& membership() = 0;
  // Pose.group_id to publish: the service's group, 0 when not in one.
  virtual msg::GroupId group_id() = 0;
};

struct AgentDriverConfig {
  bool lockstep = true;
  double dt = 0.1;              // seconds per step (a step's time is k * dt)
  double step_timeout_s = 5.0;  // clock.step_timeout_s: a waiting step is forced after half of it
};

// What a shell may want to log (the driver itself does not).
struct DriverNotice {
  enum class Kind { Forced, Waiting };
  Kind kind = Kind::Waiting;
  msg::Step step = 0;
  double waited_s = 0.0;
  std::string waiting_for;
};

class AgentDriver {
 public:
  // Why a reading was not given to the logic.
  enum class ReadingVerdict { Accepted, DropMarker, NotOurs, NotFinite };

  AgentDriver(const agent::AgentConfig& cfg, const AgentDriverConfig& dc, AgentPort& port);

  agent::AgentLogic& logic() { return logic_; }
  const agent::AgentLogic& logic() const { return logic_; }

  // Step 0: publishes the start pose.
  void start(double time_s);

  // ---- inputs (samples already checked at the wire) ----
  ReadingVerdict on_reading(const msg::Reading& r);
  // live_agents: the agents the world counts as live in that clock (Clock.live_agents); in
  // lock-step a step waits until a pose of that many agents (this one included) has come, so
  // that a peer whose first poses reach this agent late (discovery is not symmetric: our reader
  // may match its writer before its writer matches our reader) is not left out of the first
  // steps by this agent and not by the others.
  void on_clock(msg::Step step, bool stop, const std::string& reason, std::uint32_t live_agents);
  void on_peer_pose(const msg::Pose& p);
  // A peer whose pose instance is gone (its process died or left): a waiting step stops
  // waiting for it. The next pose of that peer makes it live again.
  void on_peer_gone(msg::AgentId id);
  void on_peer_measurement(const msg::Measurement& m);
  void on_group_estimate(const msg::GroupEstimate& e);
  void on_switch(const msg::SwitchRequest& s);

  // Lock-step: acts every step that the clock and the replies allow, as far as the peers' data
  // allows. Returns true if anything was published or a step completed.
  bool poll(double now_s);
  // Wall clock: one step on the agent's own timer (never waits for peers).
  void tick(double now_s);
  // Feed the group-formation service's view to the logic (the shell's protocol ran).
  void refresh_membership();

  // ---- state ----
  msg::Step acted() const { return acted_; }
  msg::Step clock_step() const { return clock_step_; }
  bool stop_requested() const { return stop_; }
  const std::string& stop_reason() const { return stop_reason_; }
  std::optional<msg::Step> pending() const { return pending_; }
  const std::string& waiting_for() const { return waiting_for_; }
  std::uint64_t forced_steps() const { return forced_steps_; }
  std::uint64_t drop_markers() const { return drop_markers_; }
  std::size_t seen_peers() const { return seen_peers_; }
  std::vector<DriverNotice> take_notices() { return std::exchange(notices_, {}); }

 private:
  bool act(msg::Step k, bool force, double now_s);
  bool route(agent::StepOutput& out);
  // Lock-step, a strategy that uses peers: the agents the world counts as live that no pose has
  // come from yet ("" when none).
  std::string unseen_peers() const;
  void publish_pose(msg::Pose p);

  agent::AgentLogic logic_;
  AgentDriverConfig dc_;
  AgentPort& port_;
  agent::Progress progress_;  // reused: its vectors keep their storage
  // Readings not yet released, sorted by (deliver_step, step), equal keys in arrival order (a
  // sorted vector: it holds a reading or two and keeps its storage from step to step).
  std::vector<msg::Reading> buffered_;
  // Per peer id: seen (a pose ever came) and live (its pose instance is alive); the logic is told
  // of a change only (add_live_peer, remove_live_peer).
  static constexpr std::uint8_t kSeen = 1, kLive = 2;
  std::vector<std::uint8_t> peer_flags_;
  std::size_t seen_peers_ = 0;
  std::optional<msg::Step> pending_;  // the step being advanced (waiting for peers' data)
  double wait_started_s_ = 0.0;
  bool wait_noticed_ = false;
  std::string waiting_for_;
  msg::Step clock_step_ = 0;
  std::uint32_t clock_live_ = 0;  // Clock.live_agents of the newest clock
  msg::Step acted_ = 0;
  msg::Step replied_through_ = 0;  // replies received for every pose step < this
  bool stop_ = false;
  std::string stop_reason_ = "stopped";
  std::uint64_t forced_steps_ = 0, drop_markers_ = 0;
  std::vector<DriverNotice> notices_;
};

}  // namespace swarm::driver
