#pragma once
// `swarm report`: pictures and a summary of a recorded run (RUN_DIR/run.db, docs/RECORDING.md):
//   trajectories   agents' paths over the field's contour map, sources, switch points, formations
//   readings       each agent's readings over steps, the groups' filtered values, switch steps
//   covariance     trace of each group filter's covariance over steps   (only with estimates)
//   snr            each group's average SNR (dB) over steps, with the back-switch threshold
//                  of a switching run                                    (only with estimates)
//   spacing        a fish school's spacing along its line q (Fig. 10)   (only fish_* runs)
//   tracking runs (a recorded swarm/target, Sec. 6.4) instead of trajectories, readings and snr:
//   tracking_paths, tracking_distance, tracking_speed (as `swarm sweep --picture`, report/mission.hpp), and a
//   "tracking" object in the summary (figures, final true and estimated target, merge steps,
//   group-target distance over steps)
//   summary.json / summary.txt
// Each picture is a PNG (and an SVG and a PDF with ReportOptions::svg and pdf). Legends sit where
// the data is not (or outside the plot), groups are named by who formed them and when, and every
// plot over steps marks the run's faults.
#include <nlohmann/json.hpp>

#include "swarm/report/layout.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace swarm::report {

struct ReportOptions {
  int width = 1000;  // pixels of every picture
  int height = 750;
  bool svg = true;  // an SVG beside every PNG
  bool pdf = true;  // and a PDF (vector, for a paper)
};

struct ReportResult {
  std::string out_dir;
  std::vector<std::string> files;      // every file written (pictures first, then the summaries)
  std::vector<PictureLayout> layouts;  // where each picture's plots, legends and texts went
  nlohmann::json summary;              // also out_dir/summary.json
  std::string text;                    // also out_dir/summary.txt
};

// Reads a run folder or run.db and writes the report into out_dir (default: RUN_DIR/report,
// i.e. a `report` folder beside the database). Throws recorder::DatabaseError without a
// database, std::runtime_error when a file cannot be written.
ReportResult make_report(const std::string& run_db_or_dir, const std::string& out_dir = "",
                         const ReportOptions& opts = {});

// A group's readable name: "group of agent L @ step S" for a group the protocol formed (its id
// carries the requesting agent L in the high 32 bits; S the step it formed, left out when
// negative), "group N" for a small id (the tracking team's pairs). The report's pictures and
// summary and `swarm run`'s summary name groups so.
std::string readable_group_name(std::int64_t id, std::int64_t formed_step);

// The summary lines of a mission run (its "tracking" or "surface" object, as make_report and
// `swarm run` put it; null when the recording had no figures), each starting with two spaces and
// ending in a newline; "" for other runs.
std::string mission_text(const nlohmann::json& summary);

}  // namespace swarm::report

namespace swarm::report {

// What `swarm run` adds to its summary once the recorder has stopped: the loss check (from
// RUN_DIR/recorder.report.json, else the database's completeness table), `swarm check` and
// `swarm report` of RUN_DIR. Never throws; problems go to "errors".
//   {"recording": {"database", "recorded_everything" (bool or null: not checked), "missing": [..],
//                  "unverified": [..], "integrity": recorder::to_json(recorder::inspect(run.db))},
//    "invariant_violations": N, "violations": ["kind: message", ...] (first 100),
//    "report_dir": DIR, "pictures": [PNG paths], "errors": [..],
//    "tracking": {..} (tracking runs only: make_report's summary "tracking")}
nlohmann::json after_run(const std::string& run_dir, const ReportOptions& opts = {});

}  // namespace swarm::report
