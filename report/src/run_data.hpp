#pragma once
// What the report reads from a run database, per agent and per group.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

struct sqlite3;

namespace swarm::report {

struct PosePoint {
  std::int64_t step = 0;
  double x = 0, y = 0, z = 0;
  std::int64_t group = 0;
  std::string mode;
};
struct ReadingPoint {
  std::int64_t step = 0;
  double value = 0;
};
struct EstimatePoint {
  std::int64_t step = 0;
  double value = 0, trace = 0, snr = 0, cx = 0, cy = 0;
  bool has_trace = false;
};
struct SwitchPoint {
  std::int64_t agent = 0, step = 0;
  double x = 0, y = 0;
  std::string from, to, reason;
};

struct RunData {
  std::string scenario_name, scenario_text, command_line, swarm_version, dds_version;
  std::uint64_t seed = 0;
  double started_wall_s = 0, ended_wall_s = 0;
  std::map<std::int64_t, std::vector<PosePoint>> poses;        // agent -> by arrival
  std::map<std::int64_t, std::vector<ReadingPoint>> readings;  // agent -> by step (not dropped)
  std::map<std::int64_t, std::vector<EstimatePoint>> estimates;  // group -> by step
  std::vector<SwitchPoint> switches;
  std::int64_t groups = 0, events = 0, faults = 0, dropped_readings = 0;
  std::int64_t max_step = 0;
  bool has_completeness = false;
  bool recorded_everything = true;
  std::vector<std::string> missing;
};

RunData load_run(sqlite3* db);

}  // namespace swarm::report
