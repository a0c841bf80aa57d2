// The checks of recorder::inspect: each adds a line to Integrity::problems.
#include "swarm/recorder/integrity.hpp"

#include <sqlite3.h>

#include "swarm/recorder/run_database.hpp"

namespace swarm::recorder {
namespace {

// Runs `sql` and returns its first column of its first row as text; nullopt-like "" with
// `error` set when SQLite fails (a damaged page is an error, not an empty answer).
struct Answer {
  bool ok = false;
  bool row = false;
  bool null = true;
  std::int64_t i = 0;
  std::string s;
  std::string error;
};

Answer ask(sqlite3* db, const std::string& sql) {
  Answer a;
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
    a.error = sqlite3_errmsg(db);
    sqlite3_finalize(st);
    return a;
  }
  const int rc = sqlite3_step(st);
  if (rc == SQLITE_ROW) {
    a.row = true;
    a.null = sqlite3_column_type(st, 0) == SQLITE_NULL;
    a.i = sqlite3_column_int64(st, 0);
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    a.s = p ? p : "";
    a.ok = true;
  } else if (rc == SQLITE_DONE) {
    a.ok = true;
  } else {
    a.error = sqlite3_errmsg(db);
  }
  sqlite3_finalize(st);
  return a;
}

struct JsonColumn {
  const char* table;
  const char* column;
  const char* type;  // json_type the readers expect: "array" or "object"
  const char* used_for;
  bool fatal;  // false: the readers skip such a row (a warning, the rest can be judged)
};
constexpr JsonColumn kJsonColumns[] = {
    {"group_states", "members", "array", "swarm check's group invariants", true},
    {"group_messages", "members", "array", "the group protocol's record", true},
    {"group_messages", "recipients", "array", "the group protocol's record", true},
    {"estimates", "covariance", "array", "the covariance picture and the tracking figures", true},
    {"estimates", "state", "array", "the tracking and surface figures", true},
    {"estimates", "hessian", "array", "the group estimates", true},
    {"estimates", "targets", "array", "the tracking figures", true},
    {"readings", "bearings", "array", "the tracking figures", true},
    {"measurements", "bearings", "array", "the tracking figures", true},
    {"events", "detail", "object", "swarm check's explanations of small groups", false},
    {"faults", "detail", "object", "swarm check's fault events", false},
};

}  // namespace

Integrity inspect(sqlite3* db) {
  Integrity out;
  const auto unreadable = [&out](std::string why) {
    out.readable = false;
    out.problems.push_back(std::move(why));
  };
  const Answer version = ask(db, "PRAGMA user_version");
  if (!version.ok) {
    unreadable("not readable as SQLite (" + version.error + ")");
    return out;
  }
  if (version.i > kSchemaVersion) {
    unreadable("schema version " + std::to_string(version.i) + " is newer than this swarm's (" +
               std::to_string(kSchemaVersion) + "): read it with the swarm that recorded it");
    return out;
  }
  // quick_check: every page reachable and well-formed (a truncated file loses the pages past its
  // end). O(pages); a second or two for the largest runs measured.
  const Answer quick = ask(db, "PRAGMA quick_check(5)");
  if (!quick.ok) {
    unreadable("damaged or truncated (" + quick.error + ")");
    return out;
  }
  if (quick.s != "ok") {
    unreadable("damaged or truncated (SQLite's quick_check: " + quick.s + ")");
    return out;
  }
  const Answer runs = ask(db, "SELECT count(*) FROM runs");
  if (!runs.ok) {
    unreadable("not a swarm run database (" + runs.error + ")");
    return out;
  }
  if (runs.i == 0) {
    unreadable("holds no run: the runs table is empty (scenario, seed and the end of the run are unknown)");
    return out;
  }
  const Answer ended = ask(db, "SELECT ended_wall_s FROM runs ORDER BY run_id DESC LIMIT 1");
  const Answer last = ask(db, "SELECT max(step) FROM poses");
  out.last_step = last.ok && !last.null ? last.i : -1;
  if (!ended.ok || ended.null) {
    out.finished = false;
    out.problems.push_back(
        "incomplete: the run has no end-of-run marker (the recorder or the launcher was killed, "
        "or the disk filled); the data ends at step " +
        (out.last_step >= 0 ? std::to_string(out.last_step) : std::string("0 (no poses)")));
  }
  for (const auto& c : kJsonColumns) {
    const std::string col = c.column;
    const Answer bad = ask(db, "SELECT count(*) FROM " + std::string(c.table) + " WHERE " + col + " IS NOT NULL AND " +
                                   col + " <> '' AND CASE WHEN json_valid(" + col + ") THEN json_type(" + col +
                                   ") <> '" + c.type + "' ELSE 1 END");
    if (!bad.ok) {
      unreadable(std::string(c.table) + "." + col + " cannot be read (" + bad.error + ")");
    } else if (bad.i > 0) {
      const Answer first = ask(db, "SELECT min(id) FROM " + std::string(c.table) + " WHERE " + col +
                                       " IS NOT NULL AND " + col + " <> '' AND CASE WHEN json_valid(" + col +
                                       ") THEN json_type(" + col + ") <> '" + c.type + "' ELSE 1 END");
      const std::string what = std::to_string(bad.i) + " rows of " + c.table + "." + col + " do not parse as a JSON " +
                               c.type + " (first: id " + std::to_string(first.i) + "); ";
      if (c.fatal)
        unreadable(what + c.used_for + " would be wrong");
      else
        out.problems.push_back(what + c.used_for + " leave them out");
    }
  }
  return out;
}

nlohmann::json to_json(const Integrity& i) {
  return {{"readable", i.readable}, {"finished", i.finished}, {"last_step", i.last_step}, {"problems", i.problems}};
}

}  // namespace swarm::recorder
