#pragma once
// A recorded mission run read back as its MissionRecord (swarm/target, the groups' EKF or surface
// estimates, the poses, the merge events of the run database), and a tracking run (Sec. 6.4) as
// its TrackEpisode: the same record an in-process sweep builds, through the same functions.
#include <optional>

#include <nlohmann/json.hpp>

#include "swarm/report/mission_record.hpp"
#include "swarm/tracking/episode.hpp"

struct sqlite3;

namespace swarm::report {

// The run's targets, mission estimates (filter ekf or surface), poses and merge steps.
MissionRecord mission_record(sqlite3* db);

// tracking_episode of the run's record (nothing when the run has no target).
std::optional<tracking::TrackEpisode> tracking_run(sqlite3* db, const scenario::TrackSpec* spec = nullptr);

}  // namespace swarm::report
