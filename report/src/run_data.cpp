#include "run_data.hpp"

#include <algorithm>

#include "swarm/recorder/query.hpp"

namespace swarm::report {

RunData load_run(sqlite3* db) {
  using recorder::Query;
  RunData r;
  {
    Query q(db,
            "SELECT scenario_name, scenario_text, seed, command_line, swarm_version, dds_version, started_wall_s,"
            " ended_wall_s FROM runs ORDER BY run_id LIMIT 1");
    if (q.next()) {
      r.scenario_name = q.s(0);
      r.scenario_text = q.s(1);
      r.seed = static_cast<std::uint64_t>(q.i(2));
      r.command_line = q.s(3);
      r.swarm_version = q.s(4);
      r.dds_version = q.s(5);
      r.started_wall_s = q.d(6);
      r.ended_wall_s = q.d(7);
    }
  }
  {
    Query q(db, "SELECT agent_id, step, x, y, z, group_id, mode FROM poses ORDER BY agent_id, incarnation, id");
    while (q.next()) {
      r.poses[q.i(0)].push_back({q.i(1), q.d(2), q.d(3), q.d(4), q.i(5), q.s(6)});
      r.max_step = std::max(r.max_step, q.i(1));
    }
  }
  {
    Query q(db, "SELECT agent_id, step, value, dropped FROM readings ORDER BY agent_id, step, id");
    while (q.next()) {
      if (q.i(3) != 0) {
        ++r.dropped_readings;
        continue;
      }
      r.readings[q.i(0)].push_back({q.i(1), q.d(2)});
    }
  }
  {
    Query q(db, "SELECT group_id, step, value, covariance_trace, snr, cx, cy FROM estimates ORDER BY group_id, step, id");
    while (q.next()) r.estimates[q.i(0)].push_back({q.i(1), q.d(2), q.d(3), q.d(4), q.d(5), q.d(6), !q.null(3)});
  }
  {
    Query q(db, "SELECT agent_id, step, x, y, from_mode, to_mode, reason FROM switches ORDER BY step, id");
    while (q.next()) r.switches.push_back({q.i(0), q.i(1), q.d(2), q.d(3), q.s(4), q.s(5), q.s(6)});
  }
  r.groups = recorder::scalar(db, "SELECT count(DISTINCT group_id) FROM group_states");
  r.events = recorder::scalar(db, "SELECT count(*) FROM events");
  r.faults = recorder::scalar(db, "SELECT count(*) FROM faults WHERE origin = 'event'");
  if (recorder::scalar(db, "SELECT count(*) FROM completeness") > 0) {
    r.has_completeness = true;
    Query q(db, "SELECT topic, process, published, recorded, missing FROM completeness WHERE status = 'missing'");
    while (q.next()) {
      r.recorded_everything = false;
      r.missing.push_back(std::to_string(q.i(4)) + " of " + std::to_string(q.i(2)) + " " + q.s(0) + " samples from " +
                          q.s(1));
    }
  }
  return r;
}

}  // namespace swarm::report
