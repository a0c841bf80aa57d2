#pragma once
// A recorded 3D level-surface run (Ch. VII) read back as its SurfaceEpisode, through the record an
// in-process sweep builds (mission_record.hpp).
#include <optional>

#include <nlohmann/json.hpp>

#include "swarm/field/field.hpp"
#include "swarm/report/mission_record.hpp"

struct sqlite3;

namespace swarm::report {

// surface_episode of the run's record (nothing when the run has no surface estimate).
std::optional<surface::SurfaceEpisode> surface_run(sqlite3* db, const field::Field& f);

}  // namespace swarm::report
