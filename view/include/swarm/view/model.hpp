#pragma once
// What `swarm view` shows of a run, step by step: the rows a run records (run.db, recorder/src/
// schema.cpp), gathered per step into frames, and the run's fixed picture (the field as a grid,
// its sources, the bounds, the switching parameters). Pure: no sockets, no SQLite, no clock
// reads; the run source (run_source.hpp) fills it, the page (/api/*) and the Foxglove channels
// (foxglove.hpp) read it. docs/VIEW.md.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarm::field {
class Field;
}

namespace swarm::view {

// Every row keeps log_s: when the recorder took the sample (recv_wall_s, Unix seconds), the log
// time of the Foxglove message.
struct PoseRow {
  std::int64_t agent = 0, incarnation = 0, step = 0;
  double time_s = 0, x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0, heading = 0;
  std::string mode;
  std::int64_t group = 0;
  double log_s = 0;
};
struct ReadingRow {
  std::int64_t agent = 0, step = 0, deliver_step = 0;
  double x = 0, y = 0, z = 0, value = 0, latency_ms = 0;
  bool dropped = false;
  double log_s = 0;
};
struct MeasurementRow {
  std::int64_t agent = 0, step = 0;
  double x = 0, y = 0, z = 0, value = 0, noise_variance = 0;
  std::int64_t group = 0;
  double log_s = 0;
};
struct EstimateRow {
  std::int64_t group = 0, step = 0, estimator = 0;
  double cx = 0, cy = 0, cz = 0, value = 0, snr = 0;
  std::optional<double> covariance_trace;
  std::string filter;
  // mu x the group's SNR at its first step + r_c (Alg. 6.2.1), once that step is reached.
  std::optional<double> threshold;
  double log_s = 0;
};
struct GroupRow {
  std::int64_t group = 0, step = 0, estimator = 0, n_min = 0;
  std::vector<std::int64_t> members;
  bool dissolved = false;
  std::string change, reason;
  double log_s = 0;
};
struct EventRow {
  std::int64_t source = 0, step = 0, severity = 0;
  double time_s = 0;
  std::string component, kind, detail;  // detail: JSON text
  double log_s = 0;
};
struct ClockRow {
  std::int64_t step = 0, live_agents = 0;
  double time_s = 0;
  bool stop = false;
  std::string reason;
  double log_s = 0;
};
struct TargetRow {
  std::int64_t target = 0, step = 0;
  double x = 0, y = 0, z = 0;
  double log_s = 0;
};

// Everything recorded for one step, each list in the order it was recorded.
struct Frame {
  std::int64_t step = 0;
  std::vector<PoseRow> poses;
  std::vector<ReadingRow> readings;
  std::vector<MeasurementRow> measurements;
  std::vector<EstimateRow> estimates;
  std::vector<GroupRow> groups;
  std::vector<EventRow> events;
  std::vector<ClockRow> clock;
  std::vector<TargetRow> targets;
};

struct Bounds {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
};

// The field sampled on an nx x ny grid over bounds (row j at y0 + (y1 - y0) j / (ny - 1)).
struct FieldGrid {
  int nx = 0, ny = 0;
  Bounds bounds;
  std::vector<double> values;  // row-major, ny rows of nx; NaN where the field is not finite
  double lo = 0, hi = 0;       // finite extremes
};
// Samples a field's z = 0 plane (the x-y projection of a 3D field).
FieldGrid sample_field(const field::Field& f, const Bounds& b, int nx, int ny);

// The run's fixed picture.
struct RunInfo {
  std::string name, strategy, field_kind;
  int dims = 2;
  int agents = 0;
  std::uint64_t seed = 0, max_steps = 0;
  double dt = 0.1;
  double started_wall_s = 0;
  struct Source {
    double x = 0, y = 0, z = 0, value = 0;
  };
  std::vector<Source> sources;
  Bounds bounds;
  std::optional<FieldGrid> grid;  // none without a field (tracking) or a scenario that parses
  // Alg. 6.2.1's back-switch (switching and cooperative strategies only).
  std::optional<double> mu;
  int r_c = 0;
  std::string problem;  // why there is no grid, or "" when there is one
};

// Bounds holding every point, padded by `pad` of the larger side on every side (and at least a
// unit square).
Bounds bounds_of(const std::vector<std::pair<double, double>>& points, double pad = 0.08);

// The frames of a run, by step, growing while the source reads. The back-switch threshold of
// each group is set on its estimates as they come (mu, r_c from RunInfo).
class Timeline {
 public:
  void set_switching(std::optional<double> mu, int r_c) {
    mu_ = mu;
    r_c_ = r_c;
  }
  void add(PoseRow r);
  void add(ReadingRow r);
  void add(MeasurementRow r);
  void add(EstimateRow r);
  void add(GroupRow r);
  void add(EventRow r);
  void add(ClockRow r);
  void add(TargetRow r);

  const std::map<std::int64_t, Frame>& frames() const { return frames_; }
  std::int64_t last_step() const { return frames_.empty() ? -1 : frames_.rbegin()->first; }
  std::size_t rows() const { return rows_; }
  // The agents seen (by id), the largest x-y extent of their poses.
  const std::map<std::int64_t, std::int64_t>& agents() const { return agent_poses_; }
  std::vector<std::pair<double, double>> pose_points() const;

 private:
  Frame& at(std::int64_t step);
  std::map<std::int64_t, Frame> frames_;
  std::map<std::int64_t, std::int64_t> agent_poses_;  // agent -> poses
  std::map<std::int64_t, std::int64_t> first_estimate_step_;
  std::map<std::int64_t, double> threshold_;
  std::optional<double> mu_;
  int r_c_ = 0;
  std::size_t rows_ = 0;
  double x0_ = 0, x1_ = -1, y0_ = 0, y1_ = -1;
};

// The page's JSON (GET /api/info, /api/frames; the page's script reads exactly these).
nlohmann::json info_json(const RunInfo& info);
// {"s": step, "p": [[agent, x, y, z, mode, group], ...], "r": [[agent, value], ...] (not
// dropped), "m": [[agent, value], ...], "e": [[group, cx, cy, cz, value, snr, threshold|null,
// estimator], ...], "g": [[group, [members], dissolved, change], ...], "ev": [[kind, component,
// severity, detail], ...], "tg": [[target, x, y, z], ...], "c": [time_s, live_agents, stop] or
// null}
nlohmann::json frame_json(const Frame& f);
// A live run's newest steps still take rows; the page and the Foxglove stream get a step once
// the run is this many steps past it (or has finished).
inline constexpr std::int64_t kSettleSteps = 2;
// Frames with from <= step (settled ones only while not finished), at most `max` of them: {"frames": [...], "next": the
// step after the last one given, "last_step", "finished"}.
nlohmann::json frames_json(const Timeline& t, std::int64_t from, std::size_t max, bool finished);

}  // namespace swarm::view
