#pragma once
// One episode of a sweep, and the figures it reports: in process (sim::run_episode: the agents'
// logic and the group protocol on the in-memory bus) or as one real multi-process `swarm run`
// (launcher::run_scenario). `swarm sweep` and `swarm reproduce` run their episodes with these.
//   source seeking, switching, fish schools: EpisodeSummary (reached the source, steps, switches,
//     group sizes)
//   track_bearing (Sec. 6.4), surface_curve (Ch. VII): MissionSummary, made in both modes by the
//     same functions from what the agents published (report/mission_record.hpp)
// An episode that fails to run carries the reason in `error`; nothing here throws for it.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/surface/episode.hpp"
#include "swarm/tracking/episode.hpp"

namespace swarm::sweep {

struct EpisodeSummary {
  std::uint64_t seed = 0;
  bool converged = false;
  std::uint64_t steps = 0;
  double final_distance = 0.0;
  std::vector<std::uint64_t> to_cooperative, to_individual;  // distinct switch steps, in order
  std::vector<std::size_t> group_sizes;  // each committed group's size when it formed, in group-id order
  std::string error;
};

struct MissionSummary {
  std::uint64_t seed = 0;
  std::string error;
  // track_bearing
  double final_distance = 0.0;        // group-target distance at the last step
  double estimate_error = 0.0;        // mean |estimated - true target position| over the second half
  double final_estimate_error = 0.0;  // at the last step
  std::vector<std::uint64_t> merge_steps;
  double speed_estimate = 0.0;  // the first group's |estimated target velocity|, mean over the last 100 steps
  std::vector<tracking::TargetFigures> targets;  // per target (more than one: the figures above are target 0's)
  // surface_curve, over the second half of the run
  double level_error = 0.0;  // median |z(r_c) - C|
  double max_level_error = 0.0;
  double direction_error = 0.0;  // median |principal-direction error|, degrees
  double within20 = 0.0;         // fraction of steps with |direction error| <= 20 degrees
};

// The episode a mission's pictures and figures are made of (nullopt when it published none).
struct MissionEpisodes {
  std::optional<tracking::TrackEpisode> track;
  std::optional<surface::SurfaceEpisode> surface;
};

// track_bearing and surface_curve (scenario::is_mission) report MissionSummary; every other
// strategy EpisodeSummary.

// In process, seed `seed` of `base`.
EpisodeSummary run_inprocess(const scenario::Scenario& base, std::uint64_t seed);
MissionSummary run_mission(const scenario::Scenario& base, std::uint64_t seed);
MissionEpisodes mission_episodes(const scenario::Scenario& s);  // s's own seed

// What a multi-process episode is: one quiet `swarm run` of scenario file `scenario` (named
// `name`) with seed `seed`, `agents` and `sets` overriding the scenario.
struct DdsEpisode {
  std::string scenario, name;
  std::uint64_t seed = 0;
  std::optional<int> agents;
  std::string runs_dir;  // the run folder's parent ("" = swarm run's default, runs/<name>-<time>-s<seed>)
  std::vector<std::string> sets;
};
// The run folder of `e`: runs_dir/<name>-s<seed> ("" with no runs_dir: swarm run chooses).
std::string run_dir(const DdsEpisode& e);
EpisodeSummary run_dds(const DdsEpisode& e);
// track: a track_bearing run (its summary's "tracking" figures), else surface_curve ("surface").
MissionSummary run_mission_dds(const DdsEpisode& e, bool track);

// Distributions of a sweep's figures (core::quantile's medians and p90s):
// {"n", "median", "p90", "min", "max"} ({"n": 0, "median": null, "p90": null} for no values).
nlohmann::json dist(const std::vector<double>& v);
// Runs `worker` on `jobs` threads and waits for all of them.

}  // namespace swarm::sweep
