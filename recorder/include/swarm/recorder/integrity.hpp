#pragma once
// What a reader may conclude from a run database before it judges the run (swarm report,
// swarm check, the launcher's verdict): whether the file can be read as a run at all, and
// whether the run in it finished. docs/RECORDING.md, "Incomplete and damaged databases".
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

struct sqlite3;

namespace swarm::recorder {

struct Integrity {
  // False: nothing in the file can be judged (a damaged or truncated file, a schema newer than
  // this swarm's, no run row, rows whose JSON does not parse). problems says which.
  bool readable = true;
  // The recorder wrote its end-of-run marker (runs.ended_wall_s of the run row): false when the
  // recorder or the launcher was killed, or the disk filled, before the run ended. The data
  // then ends at last_step.
  bool finished = true;
  std::int64_t last_step = -1;  // the last pose step recorded (-1: none)
  // One line each: what is wrong and what it means (also warnings that leave the rest readable,
  // e.g. event details that do not parse).
  std::vector<std::string> problems;
};

// Runs every check on an open database: PRAGMA user_version against kSchemaVersion, SQLite's
// quick_check (truncation, damaged pages), the runs row and its end marker, and that every JSON
// column (members, recipients, covariance, state, hessian, targets, bearings, detail) parses as
// the kind of value the readers expect. Never throws for what it finds; see Integrity.
Integrity inspect(sqlite3* db);
// {"readable", "finished", "last_step", "problems"}
nlohmann::json to_json(const Integrity& i);

}  // namespace swarm::recorder
