#pragma once
// The agent core every strategy stands on (private to swarm_agent): identity and configuration,
// the pose and its motion limits, the own readings, what the peers published (poses,
// measurements, switches), which peers are live, the group-formation service's view, and the
// step's phase. The strategies (strategy.hpp) decide; the core keeps what they decide from.
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "swarm/agent/agent.hpp"
#include "swarm/agent/step_window.hpp"
#include "swarm/strategies/gradient.hpp"

namespace swarm::agent::detail {

using Sample = strategies::PointReading;

// Where a step is (Begin and Done are the core's; the others are the strategies' sub-steps:
// Gated = the peers' data of k-1 is in, Measured = our measurement published, Merging =
// tracking's merge wait, Estimated = the estimate this step moves on is known).
enum class Phase { Begin, Gated, Measured, Merging, Estimated, Done };

struct AgentCore {
  static constexpr std::size_t kKeepSteps = 8;             // recent poses / measurements / estimates kept per source
  using StepMeasurements = std::vector<msg::Measurement>;  // one step's measurements (at most one per agent)

  explicit AgentCore(const AgentConfig& c);

  // ---- identity and motion ----
  AgentConfig cfg;
  msg::Pose pose;
  msg::Mode mode = msg::Mode::Individual;  // stamped on the pose at the end of each step
  std::optional<Vec3> place_at;            // this step's position, exactly (no motion limit)
  // max_step, and the unicycle's turn rate, applied to a wanted move.
  Vec3 limit_motion(const Vec3& move) const;

  // ---- own readings ----
  std::deque<Sample> history;                  // since the last reset, newest last (3 kept)
  StepWindow<Sample, kKeepSteps> own_by_step;  // by pose step (recent ones)
  std::vector<msg::Measurement> pending;       // own readings to publish as measurements at the step's end
  // Keeps a reading in history (3 newest) and own_by_step.
  void keep(const Sample& s);
  // Queues the reading as a measurement of this agent (stamped with the pose's group).
  void queue_measurement(const msg::Reading& r);

  // ---- peers ----
  std::map<msg::AgentId, StepWindow<msg::Pose, kKeepSteps>> peers;  // recent poses per peer
  std::set<msg::AgentId> live_peers;
  std::set<msg::AgentId> gone_peers;                      // were live, are not (dead, or between incarnations)
  StepWindow<StepMeasurements, kKeepSteps> measurements;  // of any group
  std::set<std::pair<msg::AgentId, msg::Step>> resolved;  // (requester, request step) ended
  const msg::Pose* peer_pose_at(msg::AgentId id, msg::Step s) const;
  void put_measurement(const msg::Measurement& m);  // into `measurements`, replacing the agent's
  void resolve_request(const msg::SwitchRequest& s);
  // Every agent of the team but those known to be gone (a peer not seen yet counts as live).
  bool team_member_live(msg::AgentId a) const;
  int lowest_live(const std::vector<int>& members) const;                         // -1: none
  std::vector<msg::AgentId> live_members(const std::vector<int>& members) const;  // sorted

  // ---- the group-formation service's view ----
  Membership membership;

  // ---- the step ----
  msg::Step step = 0;
  Phase phase = Phase::Done;
  bool describe_waits = true;
  static constexpr const char* kUndescribedWait = "(undescribed)";
  template <class Describe>
  void describe_wait(Progress& pr, Describe&& describe) const {
    if (describe_waits)
      pr.waiting_for = describe();
    else
      pr.waiting_for = kUndescribedWait;
  }
  // Lock-step: every live peer's pose k-1 and the outcome of every request made at k-1 are in.
  // asked_at_k_minus_1: this agent's own pose k-1 said Requesting too (the lower id goes first).
  bool gate(msg::Step k, bool asked_at_k_minus_1, Progress& pr) const;
  void event(Progress& pr, const std::string& kind, const std::string& detail) const;
  // Phase A of a cooperative or team step: our reading of step k-1 as a measurement of group
  // `gid` (marked missing when it did not arrive; `bearings` when tracking), kept and published.
  void share_own_reading(msg::Step k, msg::GroupId gid, const std::vector<double>* bearings, Progress& pr);
  // Every agent's measurement of k-1 into `have` (indexed by agent; nullptr = none or missing);
  // false while a live agent's is still to come (never when forced).
  bool team_measurements(msg::Step k, bool force, Progress& pr, std::vector<const msg::Measurement*>& have);
  // The pose of step k from `move` (or place_at), stamped with the mode and `group`; publishes
  // the pending measurements; the step is done.
  void finish_step(msg::Step k, double time_s, const Vec3& move, msg::GroupId group, Progress& pr);
};

// The measurement of agent `a` among `ms`, if any.
const msg::Measurement* of_agent(const std::vector<msg::Measurement>& ms, msg::AgentId a);

}  // namespace swarm::agent::detail
