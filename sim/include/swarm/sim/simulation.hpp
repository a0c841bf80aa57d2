#pragma once
// One episode of a scenario in one process: the drivers of the processes (swarm_driver: one
// AgentDriver per agent, the WorldDriver) wired to an in-memory bus instead of DDS. Everything an
// agent publishes reaches every peer's driver at once; the world answers every pose at once; the
// group-formation protocol runs as one groups::GroupMember per agent on the bus with a virtual
// clock (messages delivered at once, in a fixed order), and that clock is also the drivers' time
// (a step that waits for data nobody sends is forced after half of clock.step_timeout_s, as in a
// process). The noise of a reading depends only on (seed, agent, incarnation, step), so in
// lock-step this gives the trajectories of `swarm run` exactly (docs/ARCHITECTURE.md, "One path").
#include <string>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/messages.hpp"

namespace swarm::sim {

struct EpisodeOptions {
  bool record_trajectories = true;
  // Virtual seconds the protocol may take to settle a step before the episode is declared stalled.
  double stall_timeout_s = 30.0;
  // 0: the agents act in id order and protocol messages go out at once. Otherwise the seed of a
  // shuffled order: every round polls the agents in a new random order, and protocol messages
  // wait for the end of the round (over DDS the protocol's topic and the data topics are apart,
  // so a member may read a peer's estimate before or after that peer's group messages). A run
  // must not depend on it (tests/sim/order_test.cpp).
  std::uint64_t delivery_seed = 0;
  // Keep every published group estimate and the targets' true states (EpisodeResult::estimate_log,
  // targets): the figures of tracking and level-surface runs come from them.
  bool record_mission = true;
  // Polled once per step and per protocol slice (e.g. runtime::stop_requested): true ends the
  // episode where it is, with reason "interrupted".
  bool (*stop_requested)() = nullptr;
};

// A group change as the agents saw it (Committed, Dissolved, MemberLost, ...).
struct GroupRecord {
  msg::Step step = 0;
  msg::AgentId agent = 0;  // the agent that reported it
  std::string kind;
  msg::GroupId group_id = 0;
  std::vector<msg::AgentId> members;
  std::uint32_t n_min = 0;
  std::string reason;
};

struct EpisodeResult {
  msg::Step steps = 0;
  bool converged = false;
  std::string reason;
  double final_distance = 0.0;                  // smallest distance of any agent to a source at the end
  std::vector<std::vector<Vec3>> trajectories;  // [agent][step], step 0 = start
  std::vector<msg::Pose> final_poses;
  std::uint64_t readings = 0, dropped = 0;
  std::vector<msg::SwitchRequest> switches;      // every switch the agents published
  std::vector<GroupRecord> groups;               // Committed / Dissolved events (one per group)
  std::uint64_t protocol_messages = 0;           // group-formation messages sent
  std::uint64_t estimates = 0;                   // group estimates published
  std::vector<msg::Event> events;                // the agents' and the world's events (help_requested, ...)
  std::uint64_t forced_steps = 0;                // steps an agent had to force (data that never came)
  std::vector<msg::GroupEstimate> estimate_log;  // every estimate published, in order (record_mission)
  std::vector<msg::TargetState> targets;         // the targets' true states per step (record_mission)
};

// Throws std::runtime_error if the swarm stalls (an agent waits for data nobody will send).
EpisodeResult run_episode(const scenario::Scenario& s, const EpisodeOptions& opts = {});

// Steps of the first switch to cooperation (to = Cooperative, from = Individual), if any.
std::vector<msg::Step> cooperation_steps(const EpisodeResult& r);
// Steps of the switches back to individual (from = Cooperative).
std::vector<msg::Step> back_switch_steps(const EpisodeResult& r);

}  // namespace swarm::sim
