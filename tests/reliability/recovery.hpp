#pragma once
// Time from an injected fault to recovery, read from a recorded run (RUN_DIR/run.db). Every time
// is the recorder's receive time (recv_wall_s), so all of them are on one clock.
//   regroup_s   the first new group view (a group_states row: member_lost, continued,
//               estimator_moved, dissolved, recruited, ...) after the fault
//   estimate_s  the first group estimate of a step after the fault's step: the group computes
//               again (for a kill: by the new estimator if the old one died)
//   stall_s     the longest gap between consecutive world steps around the fault (the world
//               waiting for a dead agent, or paused)
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"

namespace swarm::testing {

// Every group's changes in a run's summary ("lease expired for [4]", ...), in order.
inline std::vector<std::string> group_changes(const nlohmann::json& summary) {
  std::vector<std::string> out;
  for (const auto& g : summary["groups"])
    for (const auto& c : g["changes"]) out.push_back(c.get<std::string>());
  return out;
}

inline bool any_contains(const std::vector<std::string>& v, const std::string& needle) {
  return std::any_of(v.begin(), v.end(), [&](const std::string& s) { return s.find(needle) != std::string::npos; });
}

struct Recovery {
  std::string fault;      // the fault_injected event's description
  std::int64_t step = 0;  // the world's step when it fired
  double at_s = 0;        // its recv_wall_s
  std::optional<double> regroup_s, estimate_s;
  double stall_s = 0;
  std::optional<double> end_at_s;  // the fault_ended event (window end, resume), if any
};

inline std::optional<double> first_after(sqlite3* db, const std::string& sql, double t0) {
  recorder::Query q(db, sql);
  q.bind(1, t0);
  if (q.next() && !q.null(0)) return q.d(0) - t0;
  return std::nullopt;
}

// The recovery from the `nth` fault_injected event (0-based) of the run in `run_dir`.
inline std::optional<Recovery> recovery_of(const std::string& run_dir, int nth = 0) {
  recorder::RunDatabase rdb(recorder::resolve_run_db(run_dir), recorder::RunDatabase::Mode::ReadOnly);
  sqlite3* db = rdb.handle();
  Recovery r;
  {
    recorder::Query q(
        db,
        "SELECT step, recv_wall_s, json_extract(detail, '$.description'), json_extract(detail, '$.index') "
        "FROM events WHERE kind = 'fault_injected' ORDER BY recv_wall_s LIMIT 1 OFFSET ?");
    q.bind(1, static_cast<std::int64_t>(nth));
    if (!q.next()) return std::nullopt;
    r.step = q.i(0);
    r.at_s = q.d(1);
    r.fault = q.s(2);
    recorder::Query e(db,
                      "SELECT min(recv_wall_s) FROM events WHERE kind = 'fault_ended' AND "
                      "json_extract(detail, '$.index') = ? AND recv_wall_s >= ?");
    e.bind(1, q.i(3));
    e.bind(2, r.at_s);
    if (e.next() && !e.null(0)) r.end_at_s = e.d(0);
  }
  r.regroup_s = first_after(db, "SELECT min(recv_wall_s) FROM group_states WHERE recv_wall_s > ?1", r.at_s);
  recorder::Query est(db, "SELECT min(recv_wall_s) FROM estimates WHERE recv_wall_s > ? AND step > ?");
  est.bind(1, r.at_s);
  est.bind(2, r.step);
  if (est.next() && !est.null(0)) r.estimate_s = est.d(0) - r.at_s;
  // World steps S-1 .. S+5 (first time each was announced).
  recorder::Query c(db,
                    "SELECT step, min(recv_wall_s) FROM clock WHERE step BETWEEN ? AND ? GROUP BY step ORDER BY step");
  c.bind(1, r.step - 1);
  c.bind(2, r.step + 5);
  std::optional<double> last;
  while (c.next()) {
    if (last) r.stall_s = std::max(r.stall_s, c.d(1) - *last);
    last = c.d(1);
  }
  return r;
}

inline std::string fmt_opt(const std::optional<double>& v) {
  if (!v) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f s", *v);
  return b;
}

inline void print_recovery(const std::string& scenario, const Recovery& r) {
  std::printf(
      "[ measure ] %s: %s (step %lld): new group view after %s, estimate of a later step after %s, "
      "longest world step %.2f s\n",
      scenario.c_str(), r.fault.c_str(), static_cast<long long>(r.step), fmt_opt(r.regroup_s).c_str(),
      fmt_opt(r.estimate_s).c_str(), r.stall_s);
}

}  // namespace swarm::testing
