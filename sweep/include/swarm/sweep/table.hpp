#pragma once
// A sweep's per-episode table (`swarm sweep --out DIR`): each episode as JSON (the objects
// `--json --episodes` lists) and the whole table as CSV, one row per episode, for pandas:
//   seed,converged,steps,final_distance,first_to_cooperative,first_to_individual,
//   to_cooperative,to_individual,group_sizes,error
// first_* are empty when the episode never switched; the lists are the steps (sizes) separated
// by spaces; error is quoted (CSV, RFC 4180) and empty for an episode that ran.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "swarm/sweep/episodes.hpp"

namespace swarm::sweep {

nlohmann::json episode_json(const EpisodeSummary& e);
std::string episodes_csv(const std::vector<EpisodeSummary>& episodes);

// The same for a mission sweep. track (track_bearing), target 0's figures:
//   seed,final_distance,estimate_error,final_estimate_error,first_merge_step,merge_steps,error
// else (surface_curve), over each run's second half:
//   seed,level_error,max_level_error,direction_error_deg,fraction_within_20deg,error
nlohmann::json mission_episode_json(const MissionSummary& e, bool track);
std::string missions_csv(const std::vector<MissionSummary>& episodes, bool track);

// "" if `dir` exists or can be made and a file can be written in it, else what is wrong
// ("cannot create /x/y: Permission denied"). Leaves no file behind.
std::string prepare_out_dir(const std::string& dir);
// Writes `text` to `path`; throws std::runtime_error naming the file when it cannot be written
// completely.
void write_text(const std::string& path, const std::string& text);

}  // namespace swarm::sweep
