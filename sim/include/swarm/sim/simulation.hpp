#pragma once
// One episode of a scenario in one process, with the lock-step semantics of a DDS run:
//   step 0: every agent's start pose is answered by the world;
//   step k: each agent is given its readings whose deliver_step < k (oldest first) and what its
//           peers published (poses, measurements, group estimates, switches), and advances
//           until it is done; an agent that waits for its peers' data of step k-1 is called
//           again once they have published (docs/ARCHITECTURE.md, "Strategies"); the world
//           answers every pose; the referee judges the poses of step k.
// The group-formation protocol runs as one groups::GroupMember per agent on an in-memory bus
// with a virtual clock (messages delivered at once, in a fixed order), driven exactly as the
// DDS shell drives it. Dropped readings are never delivered. The noise of a reading depends only
// on (seed, agent, incarnation, step), so this gives the trajectories of `swarm run` exactly.
#include <string>
#include <vector>

#include "swarm/messages.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::sim {

struct EpisodeOptions {
  bool record_trajectories = true;
  // Keep every group estimate the agents published (EpisodeResult::estimate_log), e.g. the
  // surface team's per-step record (filter "surface").
  bool record_estimates = false;
  // Virtual seconds the protocol may take to settle a step before the episode is declared stalled.
  double stall_timeout_s = 30.0;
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
  double final_distance = 0.0;  // smallest distance of any agent to a source at the end
  std::vector<std::vector<Vec3>> trajectories;  // [agent][step], step 0 = start
  std::vector<msg::Pose> final_poses;
  std::uint64_t readings = 0, dropped = 0;
  std::vector<msg::SwitchRequest> switches;  // every switch the agents published
  std::vector<GroupRecord> groups;           // Committed / Dissolved events (one per group)
  std::uint64_t protocol_messages = 0;       // group-formation messages sent
  std::uint64_t estimates = 0;               // group estimates published
  std::vector<msg::GroupEstimate> estimate_log;  // the estimates, in publication order (record_estimates)
  std::vector<msg::Event> events;            // the agents' events (help_requested, groups_merged, ...)
};

// Throws std::runtime_error if the swarm stalls (an agent waits for data nobody will send).
EpisodeResult run_episode(const scenario::Scenario& s, const EpisodeOptions& opts = {});

// Steps of the first switch to cooperation (to = Cooperative, from = Individual), if any.
std::vector<msg::Step> cooperation_steps(const EpisodeResult& r);
// Steps of the switches back to individual (from = Cooperative).
std::vector<msg::Step> back_switch_steps(const EpisodeResult& r);

}  // namespace swarm::sim
