// The invariants of a recorded run, each a pass over one or two tables (docs/RECORDING.md,
// "swarm check").
#include "swarm/check/check.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"

namespace swarm::check {
namespace {
using recorder::Query;
using json = nlohmann::json;

std::vector<std::uint32_t> ids_of(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  std::vector<std::uint32_t> out;
  if (j.is_array())
    for (const auto& x : j)
      if (x.is_number_unsigned()) out.push_back(x.get<std::uint32_t>());
  return out;
}

std::string list(const std::vector<std::uint32_t>& v) {
  std::string s;
  for (auto x : v) s += (s.empty() ? "" : ",") + std::to_string(x);
  return "{" + s + "}";
}

struct State {
  std::int64_t group = 0, epoch = 0, step = 0, n_min = 0;
  bool dissolved = false;
  std::vector<std::uint32_t> members;
  std::string change, reason;
};

std::vector<State> group_states(sqlite3* db) {
  std::vector<State> out;
  Query q(
      db,
      "SELECT group_id, epoch, step, n_min, dissolved, members, change, reason FROM group_states ORDER BY step, id");
  while (q.next()) out.push_back({q.i(0), q.i(1), q.i(2), q.i(3), q.i(4) != 0, ids_of(q.s(5)), q.s(6), q.s(7)});
  return out;
}

// After all announcements of a step, no agent is in two live groups. A group's latest epoch wins.
void agents_in_two_groups(const std::vector<State>& states, std::vector<Violation>& out) {
  std::map<std::int64_t, State> live;  // group -> latest state
  std::set<std::tuple<std::uint32_t, std::int64_t, std::int64_t>> reported;
  for (std::size_t i = 0; i < states.size();) {
    const std::int64_t step = states[i].step;
    for (; i < states.size() && states[i].step == step; ++i) {
      const State& s = states[i];
      auto it = live.find(s.group);
      if (it != live.end() && s.epoch < it->second.epoch) continue;  // stale announcement
      if (s.dissolved || s.members.empty())
        live.erase(s.group);
      else
        live[s.group] = s;
    }
    std::map<std::uint32_t, std::vector<std::int64_t>> groups_of;
    for (const auto& [g, s] : live)
      for (auto a : s.members) groups_of[a].push_back(g);
    for (const auto& [a, gs] : groups_of) {
      if (gs.size() < 2) continue;
      if (!reported.insert({a, gs[0], gs[1]}).second) continue;
      std::string names;
      for (auto g : gs) names += (names.empty() ? "" : " and ") + std::to_string(g);
      out.push_back(
          {"agent_in_two_groups",
           "agent " + std::to_string(a) + " is a member of groups " + names + " at step " + std::to_string(step),
           static_cast<std::uint64_t>(step)});
    }
  }
}

// A live group below N_min is fine when an event names the group (detail "group"/"group_id") or
// a lost member (detail "agent") within the 10 steps before, or when the announcement itself
// gives a change and a reason.
void groups_below_min(sqlite3* db, const std::vector<State>& states, std::vector<Violation>& out) {
  struct Ev {
    std::int64_t step;
    std::int64_t group = -1, agent = -1;
  };
  std::vector<Ev> events;
  Query q(db, "SELECT step, detail FROM events");
  while (q.next()) {
    Ev e{q.i(0)};
    const json d = json::parse(q.s(1), nullptr, false);
    if (d.is_object()) {
      for (const char* k : {"group", "group_id"})
        if (d.contains(k) && d[k].is_number_integer()) e.group = d[k].get<std::int64_t>();
      if (d.contains("agent") && d["agent"].is_number_integer()) e.agent = d["agent"].get<std::int64_t>();
    }
    if (e.group >= 0 || e.agent >= 0) events.push_back(e);
  }
  std::map<std::int64_t, std::vector<std::uint32_t>> previous;  // group -> members before
  for (const State& s : states) {
    const auto before = previous[s.group];
    previous[s.group] = s.members;
    if (s.dissolved || s.n_min <= 0 || static_cast<std::int64_t>(s.members.size()) >= s.n_min) continue;
    if (!s.change.empty() && !s.reason.empty()) continue;
    const bool explained = std::any_of(events.begin(), events.end(), [&](const Ev& e) {
      if (e.step < s.step - 10 || e.step > s.step + 1) return false;
      if (e.group == s.group) return true;
      return e.agent >= 0 && std::count(before.begin(), before.end(), static_cast<std::uint32_t>(e.agent)) > 0;
    });
    if (explained) continue;
    out.push_back({"group_below_min",
                   "group " + std::to_string(s.group) + " has " + std::to_string(s.members.size()) + " members " +
                       list(s.members) + " < N_min " + std::to_string(s.n_min) + " at step " + std::to_string(s.step) +
                       " and no event says why",
                   static_cast<std::uint64_t>(s.step)});
  }
}

void readings_before_taken(sqlite3* db, std::vector<Violation>& out) {
  Query q(
      db,
      "SELECT agent_id, incarnation, step, deliver_step, taken_time_s, delivered_time_s FROM readings"
      " WHERE deliver_step < step OR (taken_time_s > 0 AND delivered_time_s > 0 AND delivered_time_s < taken_time_s - 1e-6)"
      " ORDER BY id");
  while (q.next()) {
    const std::string who = "agent " + std::to_string(q.i(0)) + " (incarnation " + std::to_string(q.i(1)) + ")";
    if (q.i(3) < q.i(2))
      out.push_back({"reading_before_taken",
                     who + ": reading taken at step " + std::to_string(q.i(2)) + " is deliverable at step " +
                         std::to_string(q.i(3)) + ", before it was taken",
                     static_cast<std::uint64_t>(q.i(2))});
    else
      out.push_back({"reading_before_taken",
                     who + ": reading of step " + std::to_string(q.i(2)) + " delivered " +
                         std::to_string(q.d(4) - q.d(5)) + " s before it was taken",
                     static_cast<std::uint64_t>(q.i(2))});
  }
}

void steps_monotonic(sqlite3* db, std::vector<Violation>& out) {
  Query q(db, "SELECT agent_id, incarnation, step FROM poses ORDER BY agent_id, incarnation, id");
  std::int64_t agent = -1, inc = -1, last = -1;
  while (q.next()) {
    if (q.i(0) != agent || q.i(1) != inc) {
      agent = q.i(0);
      inc = q.i(1);
      last = q.i(2);
      continue;
    }
    if (q.i(2) < last)
      out.push_back({"step_not_monotonic",
                     "agent " + std::to_string(agent) + " (incarnation " + std::to_string(inc) +
                         "): step went back from " + std::to_string(last) + " to " + std::to_string(q.i(2)),
                     static_cast<std::uint64_t>(q.i(2))});
    last = std::max(last, q.i(2));
  }
}

// Every planned fault is matched by a fault event of the same kind and target, at or after its
// step (each event matches one plan).
void faults_have_events(sqlite3* db, std::vector<Violation>& out) {
  struct F {
    std::int64_t step;
    std::string kind, target;
    bool used = false;
  };
  std::vector<F> plans, events;
  Query q(db, "SELECT origin, step, lower(kind), target FROM faults ORDER BY step, id");
  while (q.next()) (q.s(0) == "plan" ? plans : events).push_back({q.i(1), q.s(2), q.s(3)});
  for (const F& p : plans) {
    auto it = std::find_if(events.begin(), events.end(), [&](const F& e) {
      return !e.used && e.step + 1 >= p.step && (e.kind == p.kind || e.kind.find(p.kind) != std::string::npos) &&
             (p.target.empty() || e.target == p.target);
    });
    if (it != events.end()) {
      it->used = true;
      continue;
    }
    out.push_back({"fault_without_event",
                   "fault " + p.kind + (p.target.empty() ? "" : " on " + p.target) + " planned at step " +
                       std::to_string(p.step) + " has no fault event",
                   static_cast<std::uint64_t>(p.step)});
  }
}

}  // namespace

std::vector<Violation> check_database(sqlite3* db) {
  std::vector<Violation> out;
  const auto states = group_states(db);
  agents_in_two_groups(states, out);
  groups_below_min(db, states, out);
  readings_before_taken(db, out);
  steps_monotonic(db, out);
  faults_have_events(db, out);
  return out;
}

std::vector<Rejected> rejected_samples(sqlite3* db) {
  // By process: the rows of its first rejections, replaced by its final count when it wrote one.
  std::map<std::string, std::vector<Rejected>> firsts, finals;
  Query q(
      db,
      "SELECT coalesce(writer, ''), kind, detail FROM events WHERE kind IN ('sample_rejected', 'samples_rejected') ORDER BY id");
  while (q.next()) {
    const json d = json::parse(q.s(2), nullptr, false);
    if (!d.is_object()) continue;
    const auto row = [&](const json& r) {
      return Rejected{q.s(0), r.value("topic", std::string()), r.value("writer", std::string()),
                      r.value("reason", std::string()), r.value("count", std::uint64_t{1})};
    };
    if (q.s(1) == "sample_rejected") {
      firsts[q.s(0)].push_back(row(d));
    } else if (d.contains("counts") && d["counts"].is_array()) {
      auto& f = finals[q.s(0)];
      f.clear();
      for (const auto& r : d["counts"])
        if (r.is_object()) f.push_back(row(r));
    }
  }
  std::vector<Rejected> out;
  for (auto& [process, rows] : firsts)
    if (!finals.count(process)) out.insert(out.end(), rows.begin(), rows.end());
  for (auto& [process, rows] : finals) out.insert(out.end(), rows.begin(), rows.end());
  return out;
}

Judgement judge_run(const std::string& run_db_or_dir) {
  const std::string path = recorder::resolve_run_db(run_db_or_dir);
  recorder::RunDatabase db(path, recorder::RunDatabase::Mode::ReadOnly);
  Judgement j;
  j.integrity = recorder::inspect(db.handle());
  if (!j.integrity.readable) {
    std::string why;
    for (const auto& p : j.integrity.problems) why += (why.empty() ? "" : "; ") + p;
    throw recorder::DatabaseError(path + ": cannot be judged: " + why);
  }
  j.violations = check_database(db.handle());
  j.rejected = rejected_samples(db.handle());
  return j;
}

std::vector<Violation> check_run(const std::string& run_db_or_dir) { return judge_run(run_db_or_dir).violations; }

json to_json(const std::vector<Violation>& v) {
  json by_kind = json::object();
  for (const auto& k : violation_kinds()) by_kind[k] = 0;
  json list = json::array();
  for (const auto& x : v) {
    by_kind[x.kind] = by_kind.value(x.kind, 0) + 1;
    list.push_back({{"kind", x.kind}, {"step", x.step}, {"message", x.message}});
  }
  return {{"violations", v.size()}, {"by_kind", by_kind}, {"list", list}};
}

json to_json(const Judgement& j) {
  json out = to_json(j.violations);
  std::uint64_t total = 0;
  json list = json::array();
  for (const auto& r : j.rejected) {
    total += r.count;
    list.push_back(
        {{"process", r.process}, {"topic", r.topic}, {"writer", r.writer}, {"reason", r.reason}, {"count", r.count}});
  }
  out["rejected"] = {{"total", total}, {"list", list}};
  out["database"] = recorder::to_json(j.integrity);
  return out;
}

}  // namespace swarm::check
