#pragma once
// A recorded 3D level-surface run (Ch. VII: the swarm's "surface" estimates and the poses of the
// run database) read back as the in-process episode's SurfaceEpisode, so that `swarm report`
// draws and summarises a `swarm run` with the pictures and figures of `swarm sweep --picture`.
#include <optional>

#include <nlohmann/json.hpp>

#include "swarm/field/field.hpp"
#include "swarm/surface/episode.hpp"

struct sqlite3;

namespace swarm::report {

// Nothing when the run has no surface estimate (it was not a surface_curve run). Step k holds
// the centre and the agents where the readings of step k were taken, the team's estimates of k,
// and the truth of the field at the centre.
std::optional<surface::SurfaceEpisode> surface_run(sqlite3* db, const field::Field& f);

// The summary's "surface" object, over the second half of the steps (after settling): median and
// largest |z(r_c) - C|, median |principal-direction error|, the fraction of steps within 20
// degrees (the thesis's band, Fig. 41), and the centre and the filter's z at the end.
nlohmann::json surface_summary(const surface::SurfaceEpisode& e, double level);

}  // namespace swarm::report
