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

// "" if `dir` exists or can be made and a file can be written in it, else what is wrong
// ("cannot create /x/y: Permission denied"). Leaves no file behind.
std::string prepare_out_dir(const std::string& dir);
// Writes `text` to `path`; throws std::runtime_error naming the file when it cannot be written
// completely.
void write_text(const std::string& path, const std::string& text);

}  // namespace swarm::sweep
