// The loss check of a run: what was recorded per (topic, writer) against what the publishers
// reported they wrote (their PublisherReports, else their report files), stored in the
// `completeness` table (docs/RECORDING.md).
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "swarm/recorder/run_database.hpp"

namespace swarm::recorder {

std::vector<Completeness> RunDatabase::check_completeness(const ReportedCounts& extra) {
  flush();
  // What was stored, per (topic, writer).
  static const std::pair<const char*, const char*> tables[] = {{"swarm/pose", "poses"},
                                                               {"swarm/reading", "readings"},
                                                               {"swarm/measurement", "measurements"},
                                                               {"swarm/clock", "clock"},
                                                               {"swarm/group/msg", "group_messages"},
                                                               {"swarm/group/state", "group_states"},
                                                               {"swarm/group/estimate", "estimates"},
                                                               {"swarm/switch", "switches"},
                                                               {"swarm/event", "events"},
                                                               {"swarm/target", "targets"}};
  std::map<std::pair<std::string, std::string>, Completeness> rows;
  std::set<std::string> known_topics;
  for (const auto& [topic, table] : tables) {
    known_topics.insert(topic);
    const std::string sql = std::string("SELECT writer, count(*) FROM ") + table + " GROUP BY writer";
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) throw DatabaseError(sqlite3_errmsg(db_));
    while (sqlite3_step(s) == SQLITE_ROW) {
      const auto* w = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
      Completeness c;
      c.topic = topic;
      c.process = w ? w : "";
      c.recorded = static_cast<std::uint64_t>(sqlite3_column_int64(s, 1));
      rows[{c.topic, c.process}] = c;
    }
    sqlite3_finalize(s);
  }
  // What was published: the PublisherReports (summed over a process's incarnations, i.e. pids),
  // then report files for (topic, process) pairs the PublisherReports leave out.
  std::map<std::pair<std::string, std::string>, std::uint64_t> published;
  {
    sqlite3_stmt* s = nullptr;
    const char* sql =
        "SELECT topic, process, sum(written) FROM (SELECT topic, process, pid, max(written) AS written"
        " FROM publisher_reports GROUP BY topic, process, pid) GROUP BY topic, process";
    if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK) throw DatabaseError(sqlite3_errmsg(db_));
    while (sqlite3_step(s) == SQLITE_ROW) {
      const std::string topic = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
      const std::string process = reinterpret_cast<const char*>(sqlite3_column_text(s, 1));
      const auto n = static_cast<std::uint64_t>(sqlite3_column_int64(s, 2));
      if (n > 0) published[{topic, process}] = n;
    }
    sqlite3_finalize(s);
  }
  for (const auto& [topic, per] : extra)
    for (const auto& [process, n] : per)
      if (n > 0 && !published.count({topic, process})) published[{topic, process}] = n;
  for (const auto& [key, n] : published) {
    if (!known_topics.count(key.first)) continue;
    auto& c = rows[key];
    c.topic = key.first;
    c.process = key.second;
    c.published = static_cast<std::int64_t>(n);
  }
  std::vector<Completeness> out;
  for (auto& [key, c] : rows) {
    if (c.published < 0)
      c.status = "no_report";
    else if (c.recorded < static_cast<std::uint64_t>(c.published))
      c.status = "missing";
    else if (c.recorded > static_cast<std::uint64_t>(c.published))
      c.status = "extra";
    else
      c.status = "complete";
    out.push_back(c);
  }
  if (!read_only_) {
    exec("BEGIN");
    exec("DELETE FROM completeness");
    auto* s =
        prepare("INSERT INTO completeness (topic, process, published, recorded, missing, status) VALUES (?,?,?,?,?,?)");
    for (const auto& c : out) {
      bind_text(s, 1, c.topic);
      bind_text(s, 2, c.process);
      if (c.published >= 0) sqlite3_bind_int64(s, 3, c.published);
      sqlite3_bind_int64(s, 4, static_cast<sqlite3_int64>(c.recorded));
      sqlite3_bind_int64(s, 5, static_cast<sqlite3_int64>(c.missing()));
      bind_text(s, 6, c.status);
      step_reset(s);
    }
    exec("COMMIT");
  }
  return out;
}

ReportedCounts read_report_files(const std::string& run_dir) {
  ReportedCounts out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(run_dir, ec)) {
    const std::string name = e.path().filename().string();
    const std::string suffix = ".report.json";
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    std::ifstream f(e.path());
    const auto j = nlohmann::json::parse(f, nullptr, false);
    if (!j.is_object() || !j.contains("process") || !j["process"].is_string() || !j.contains("topics") ||
        !j["topics"].is_object())
      continue;
    const std::string process = j["process"].get<std::string>();
    for (const auto& [topic, c] : j["topics"].items())
      if (c.is_object() && c.contains("written") && c["written"].is_number_unsigned())
        out[topic][process] += c["written"].get<std::uint64_t>();
  }
  return out;
}

nlohmann::json completeness_json(const std::vector<Completeness>& rows) {
  nlohmann::json a = nlohmann::json::array(), missing = nlohmann::json::array(), unknown = nlohmann::json::array();
  bool all = true;
  for (const auto& c : rows) {
    a.push_back({{"topic", c.topic},
                 {"process", c.process},
                 {"published", c.published >= 0 ? nlohmann::json(c.published) : nlohmann::json(nullptr)},
                 {"recorded", c.recorded},
                 {"missing", c.missing()},
                 {"status", c.status}});
    if (c.status == "missing") {
      all = false;
      missing.push_back(std::to_string(c.missing()) + " of " + std::to_string(c.published) + " " + c.topic +
                        " samples from " + c.process);
    } else if (c.status == "no_report") {
      unknown.push_back(c.topic + " from " + c.process);
    }
  }
  return {{"recorded_everything", all}, {"missing", missing}, {"unverified", unknown}, {"rows", a}};
}

}  // namespace swarm::recorder
