#pragma once
// A recorded bearings-only tracking run (Sec. 6.4: swarm/target, the groups' EKF estimates and
// the poses of the run database) read back as the in-process episode's TrackEpisode, so that
// `swarm report` draws and summarises a `swarm run` with the pictures and figures that
// `swarm sweep --picture` gives an in-process episode.
#include <optional>

#include <nlohmann/json.hpp>

#include "swarm/tracking/episode.hpp"

struct sqlite3;

namespace swarm::report {

// Nothing when the run has no target (it was not a tracking run). Step s of the episode holds
// the targets at s, the groups' estimates of s (computed from the bearings of s, at step s + 1)
// and the agents where they moved at step s + 1, as in tracking::run_episode. `spec` (the run's
// strategy) says which target a group tracks (its first member's); without it, target 0.
std::optional<tracking::TrackEpisode> tracking_run(sqlite3* db, const scenario::TrackSpec* spec = nullptr);

// The summary's "tracking" object: the figures of tracking::figures, the true and estimated
// target state at the end, the groups at the end, and the group-target distance and estimate
// error over steps (every `every`-th step and the last).
nlohmann::json tracking_summary(const tracking::TrackEpisode& e, std::size_t every = 10);

}  // namespace swarm::report
