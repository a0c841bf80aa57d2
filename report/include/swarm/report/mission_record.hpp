#pragma once
// What a tracking (Sec. 6.4) or level-surface (Ch. VII) run published that its figures are made
// of: the targets' true states, the groups' estimates, the poses and the merge steps. A recorded
// run (swarm report, from run.db) and an in-process episode (swarm sweep, from sim::EpisodeResult)
// both fill one, and the same functions below turn it into the episode that pictures and
// figures are drawn from: one path, so the two give the same figures for the same samples.
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "swarm/config/scenario.hpp"
#include "swarm/field/field.hpp"
#include "swarm/messages.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm/surface/episode.hpp"
#include "swarm/tracking/episode.hpp"

namespace swarm::report {

struct MissionRecord {
  std::vector<msg::TargetState> targets;      // any order; target_id < 16 counts
  std::vector<msg::GroupEstimate> estimates;  // in the order they were published (recorded)
  std::vector<msg::Pose> poses;               // per agent in the order of its lives and steps
  std::vector<msg::Step> merge_steps;         // the `step` of every groups_merged event
};

// What an in-process episode published (EpisodeOptions::record_mission and record_trajectories).
MissionRecord mission_record(const sim::EpisodeResult& r);

// Nothing when the record has no target (not a tracking run). Step s of the episode holds the
// targets at s, the groups' EKF estimates of s (computed from the bearings of s, at step s + 1)
// and the agents where they moved at step s + 1. `spec` (the run's strategy) says which target a
// group tracks (its first member's); without it, target 0.
std::optional<tracking::TrackEpisode> tracking_episode(const MissionRecord& r, const scenario::TrackSpec* spec);

// Nothing when the record has no surface estimate (not a surface_curve run). Step k holds the
// centre and the agents where the readings of step k were taken, the team's estimates of k, and
// the truth of the field at the centre.
std::optional<surface::SurfaceEpisode> surface_episode(const MissionRecord& r, const field::Field& f);

// The summary's "tracking" object: the figures of tracking::figures, the true and estimated
// target state at the end, the groups at the end, and the group-target distance and estimate
// error over steps (every `every`-th step and the last).
nlohmann::json tracking_summary(const tracking::TrackEpisode& e, std::size_t every = 10);

// The summary's "surface" object, over the second half of the steps (after settling): median and
// largest |z(r_c) - C|, median |principal-direction error|, the fraction of steps within 20
// degrees (the thesis's band, Fig. 41), and the centre and the filter's z at the end.
nlohmann::json surface_summary(const surface::SurfaceEpisode& e, double level);

}  // namespace swarm::report
