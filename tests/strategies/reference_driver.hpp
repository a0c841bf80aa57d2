#pragma once
// An in-process reference driver for the strategies (tests only): N agents of a scenario on a
// field::World in lock-step, every reading delivered at once (latency and drops of the scenario
// are ignored, as in sim/'s lock-step mode with zero latency). It plays the part of AgentLogic
// (individual gradient seeking eq. (49)-(52)) and of the transport (every member sees every
// measurement and every GroupEstimate), so that the strategies' behaviour can be measured over
// many seeds without DDS.
#include <cstdint>
#include <string>
#include <vector>

#include "swarm/scenario/scenario.hpp"

namespace swarm::strategies::testing {

struct EpisodeResult {
  bool converged = false;
  std::uint64_t steps = 0;          // the step at which the stop condition held (or max_steps)
  double final_distance = 0.0;      // nearest agent (or group centre) to the source
  std::vector<std::uint64_t> to_cooperative;  // T_s of every switch to cooperation
  std::vector<std::uint64_t> requests;        // steps at which an agent asked for cooperation
  std::vector<std::uint64_t> to_individual;   // steps of every switch back
  int group_size = 0;               // members of the (last) group
  int n_min = 0;                    // N_min computed by the requester (0 if variant all, -1 if infeasible)
  double max_pair_error = 0.0;      // fish_two: max | |r2 - r1| - a | after the first 50 steps
};

// One episode of scenario `s` with seed `seed` (the scenario's own seed is replaced).
EpisodeResult run_episode(const scenario::Scenario& s, std::uint64_t seed);

// Loads SWARM_SOURCE_DIR/scenarios/NAME.yaml.
scenario::Scenario shipped(const std::string& name);

}  // namespace swarm::strategies::testing
