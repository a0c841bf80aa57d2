#pragma once
// Pictures of the missions' episodes: an in-process episode (swarm sweep --picture), or a recorded
// tracking run read back as one (report/src/tracking_run.hpp, swarm report):
//   track_bearing (Sec. 6.4, swarm_tracking)
//     tracking_paths      target path, the groups' estimates and centres, agents' end positions,
//                         merge points (Fig. 30-33 kinds)
//     tracking_distance   group-target distance and estimate error over steps, merge steps
//     tracking_speed      the estimated target speed against the true one (Fig. 33)
//   surface_curve (Ch. VII, swarm_surface)
//     surface_views       the level surface C and the centre's path in three projected views
//                         (x-y, x-z, y-z slices through the path's mean; Fig. 39-40 kinds)
//     surface_value       z(r_c) (true and the filter's) over steps, with C
//     surface_direction   principal-direction error over steps with +-20 degrees (Fig. 41)
// Each picture is base + ".png" (and ".svg" with svg, ".pdf" with pdf). Throws std::runtime_error when a file
// cannot be written.
#include <cstdint>
#include <string>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/report/layout.hpp"
#include "swarm/surface/episode.hpp"
#include "swarm/tracking/episode.hpp"

namespace swarm::report {

// A fault to mark on the plots over steps: at `step` (the run's step), until `end` for a window.
struct StepMark {
  std::int64_t step = 0, end = -1;  // end -1: an instant (kill, restart) or a window that never ended
  bool window = false;              // pause, partition, drop, delay
  std::string label;                // "kill agent-3", "partition 0,1"
};

struct MissionPictureOptions {
  int width = 1000;
  int height = 750;
  bool svg = false;
  bool pdf = false;
  std::vector<PictureLayout>* layouts = nullptr;  // when given, each picture's layout is appended
  std::vector<StepMark> marks;                    // a recorded run's faults, marked on every plot over steps
};

// Writes into out_dir (created); returns the files written.
std::vector<std::string> tracking_pictures(const tracking::TrackEpisode& e, const std::string& out_dir,
                                           const std::string& title, const MissionPictureOptions& o = {});
std::vector<std::string> surface_pictures(const surface::SurfaceEpisode& e, const scenario::Scenario& s,
                                          const std::string& out_dir, const std::string& title,
                                          const MissionPictureOptions& o = {});

}  // namespace swarm::report
