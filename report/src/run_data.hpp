#pragma once
// What the report reads from a run database, per agent and per group.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "swarm/report/mission.hpp"
#include "swarm/report/report.hpp"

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
// A group as a reader knows it: who formed it, when, and how many it had.
struct GroupInfo {
  std::int64_t leader = -1;       // the agent whose request formed it (the id's high 32 bits), -1 unknown
  std::int64_t formed_step = -1;  // -1 unknown
  std::int64_t members = 0;       // the most it had
  std::int64_t dissolved_step = -1;
  std::string name;  // "group of agent 3 @ step 40": readable, unique in the run
};
// A group's formation or dissolution as the group announced it (swarm/group/state: change, reason).
struct GroupChange {
  std::int64_t group = 0, step = 0;
  bool formed = true;  // formed / formed_below_n_min; else dissolved
  std::string change, reason;
};
// A fault to mark on the plots over steps (kill, pause, partition windows, restarts).
using EventMark = StepMark;

struct RunData {
  std::string scenario_name, scenario_text, command_line, swarm_version, dds_version;
  std::uint64_t seed = 0;
  double started_wall_s = 0, ended_wall_s = 0;
  std::map<std::int64_t, std::vector<PosePoint>> poses;          // agent -> by arrival
  std::map<std::int64_t, std::vector<ReadingPoint>> readings;    // agent -> by step (not dropped)
  std::map<std::int64_t, std::vector<EstimatePoint>> estimates;  // group -> by step
  std::map<std::int64_t, GroupInfo> group_info;                  // every group of estimates or group_states
  std::vector<SwitchPoint> switches;
  std::vector<GroupChange> group_changes;  // each group's first formation and dissolution, by step
  std::vector<EventMark> marks;            // faults and restarts, by step
  std::int64_t groups = 0, events = 0, faults = 0, dropped_readings = 0;
  std::int64_t max_step = 0;
  bool has_completeness = false;
  bool recorded_everything = true;
  std::vector<std::string> missing;
  // The group's readable name ("group <id>" when the run never announced it).
  std::string group_name(std::int64_t g) const;
};

RunData load_run(sqlite3* db);

}  // namespace swarm::report
