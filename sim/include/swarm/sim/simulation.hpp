#pragma once
// One episode of a scenario in one process, with the lock-step semantics of a DDS run:
//   step 0: every agent's start pose is answered by the world;
//   step k: each agent is given its readings whose deliver_step < k (oldest first) and the
//           poses its peers published at step k-1, then acts; the world answers every pose;
//   the referee judges the poses of step k (stop when converged or at max_steps).
// Dropped readings are never delivered. The noise of a reading depends only on
// (seed, agent, incarnation, step), so this gives the trajectories of `swarm run` exactly.
#include <string>
#include <vector>

#include "swarm/messages.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::sim {

struct EpisodeOptions {
  bool record_trajectories = true;
};

struct EpisodeResult {
  msg::Step steps = 0;
  bool converged = false;
  std::string reason;
  double final_distance = 0.0;  // smallest distance of any agent to a source at the end
  std::vector<std::vector<Vec3>> trajectories;  // [agent][step], step 0 = start
  std::vector<msg::Pose> final_poses;
  std::uint64_t readings = 0, dropped = 0;
};

EpisodeResult run_episode(const scenario::Scenario& s, const EpisodeOptions& opts = {});

}  // namespace swarm::sim
