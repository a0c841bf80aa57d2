#include "run_data.hpp"

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

#include "swarm/recorder/query.hpp"

namespace swarm::report {

std::string readable_group_name(std::int64_t id, std::int64_t formed_step) {
  const auto leader = static_cast<std::int64_t>(static_cast<std::uint64_t>(id) >> 32);
  std::string s =
      id >= (std::int64_t{1} << 32) ? "group of agent " + std::to_string(leader) : "group " + std::to_string(id);
  if (formed_step >= 0) s += " @ step " + std::to_string(formed_step);
  return s;
}

std::string RunData::group_name(std::int64_t g) const {
  const auto it = group_info.find(g);
  return it != group_info.end() && !it->second.name.empty() ? it->second.name : readable_group_name(g, -1);
}

namespace {

// Groups: the first formed_step announced, the most members, the step it dissolved (else the
// first estimate's step); then names, made unique with #2, #3 when a leader formed two groups at
// one step (a retried request).
void load_groups(sqlite3* db, RunData& r) {
  using recorder::Query;
  {
    Query q(db,
            "SELECT group_id, min(formed_step), max(n_members), min(CASE WHEN dissolved != 0 THEN step END) "
            "FROM group_states GROUP BY group_id");
    while (q.next()) {
      GroupInfo& g = r.group_info[q.i(0)];
      if (!q.null(1)) g.formed_step = q.i(1);
      g.members = q.i(2);
      if (!q.null(3)) g.dissolved_step = q.i(3);
    }
  }
  {
    // Why each group formed and dissolved: its first announcement of each (every member of a
    // group that dissolves announces it).
    Query q(db,
            "SELECT group_id, step, change, reason, dissolved FROM group_states "
            "WHERE change IN ('formed', 'formed_below_n_min') OR dissolved != 0 ORDER BY step, id");
    std::set<std::pair<std::int64_t, bool>> seen;
    while (q.next()) {
      const bool formed = q.i(4) == 0;
      if (!seen.insert({q.i(0), formed}).second) continue;
      r.group_changes.push_back({q.i(0), q.i(1), formed, q.s(2), q.s(3)});
    }
  }
  for (const auto& [id, es] : r.estimates) {
    GroupInfo& g = r.group_info[id];
    if (g.formed_step < 0 && !es.empty()) g.formed_step = es.front().step;
  }
  std::map<std::string, int> seen;
  for (auto& [id, g] : r.group_info) {
    if (id >= (std::int64_t{1} << 32)) g.leader = static_cast<std::int64_t>(static_cast<std::uint64_t>(id) >> 32);
    g.name = readable_group_name(id, g.formed_step);
    if (const int n = ++seen[g.name]; n > 1) g.name += " #" + std::to_string(n);
  }
}

// Fault events as marks: fault_injected starts one (an instant for kill and restart, a window for
// the rest), the fault_ended of the same firing (detail "index") ends its window; a restart's
// new start is an instant of its own.
void load_marks(sqlite3* db, RunData& r) {
  using recorder::Query;
  using json = nlohmann::json;
  std::map<std::int64_t, std::size_t> open;  // firing index -> mark
  Query q(db,
          "SELECT step, kind, detail FROM events WHERE kind IN ('fault_injected', 'fault_ended') ORDER BY step, id");
  while (q.next()) {
    const json d = json::parse(q.s(2), nullptr, false);
    if (!d.is_object()) continue;
    const std::string fault = d.value("fault", std::string());
    const std::int64_t index =
        d.contains("index") && d["index"].is_number_integer() ? d["index"].get<std::int64_t>() : -1;
    std::string who = d.value("process", d.value("target", std::string()));
    if (d.contains("agents") && d["agents"].is_array()) {
      who.clear();
      for (const auto& a : d["agents"]) who += (who.empty() ? "" : ",") + a.dump();
    }
    if (q.s(1) == "fault_injected") {
      const bool window = fault != "kill" && fault != "restart" && fault != "resume" && fault != "skew";
      r.marks.push_back({q.i(0), -1, window, fault + (who.empty() ? "" : " " + who)});
      if (index >= 0) open[index] = r.marks.size() - 1;
    } else if (const auto it = open.find(index); it != open.end()) {
      EventMark& m = r.marks[it->second];
      if (m.window)
        m.end = q.i(0);
      else if (fault == "start")
        r.marks.push_back({q.i(0), -1, false, "restarted " + who});
      open.erase(it);
    }
  }
}

}  // namespace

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
    Query q(db,
            "SELECT group_id, step, value, covariance_trace, snr, cx, cy FROM estimates ORDER BY group_id, step, id");
    while (q.next()) r.estimates[q.i(0)].push_back({q.i(1), q.d(2), q.d(3), q.d(4), q.d(5), q.d(6), !q.null(3)});
  }
  {
    Query q(db, "SELECT agent_id, step, x, y, from_mode, to_mode, reason FROM switches ORDER BY step, id");
    while (q.next()) r.switches.push_back({q.i(0), q.i(1), q.d(2), q.d(3), q.s(4), q.s(5), q.s(6)});
  }
  load_groups(db, r);
  load_marks(db, r);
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
