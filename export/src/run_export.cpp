// The exports read the run database table by table with recorder::Query; the topics' tables and
// their columns come from the database itself (pragma_table_info), so a new column is exported
// without a change here. What is written: docs/RECORDING.md, "Export".
#include "swarm/export/run_export.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include "swarm/export/csv.hpp"
#include "swarm/export/mcap_writer.hpp"
#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"

namespace swarm::exporter {
namespace fs = std::filesystem;
using recorder::Query;
using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

namespace {

// A table of the run database that holds one DDS topic's samples (recorder/src/schema.cpp).
struct TopicTable {
  const char* table;
  const char* topic;        // the DDS topic
  const char* name;         // short name: CSV file, MCAP topic's last part
  const char* schema_name;  // MCAP schema name (ROS 2 style, as the interop issue names types)
  bool per_agent;           // one MCAP channel per agent_id
};
constexpr TopicTable kTopics[] = {
    {"poses", "swarm/pose", "pose", "swarm_msgs/msg/Pose", true},
    {"readings", "swarm/reading", "reading", "swarm_msgs/msg/Reading", true},
    {"measurements", "swarm/measurement", "measurement", "swarm_msgs/msg/Measurement", true},
    {"clock", "swarm/clock", "clock", "swarm_msgs/msg/Clock", false},
    {"group_messages", "swarm/group/msg", "group_msg", "swarm_msgs/msg/GroupMessage", false},
    {"group_states", "swarm/group/state", "group_state", "swarm_msgs/msg/GroupState", false},
    {"estimates", "swarm/group/estimate", "group_estimate", "swarm_msgs/msg/GroupEstimate", false},
    {"switches", "swarm/switch", "switch", "swarm_msgs/msg/SwitchRequest", false},
    {"events", "swarm/event", "event", "swarm_msgs/msg/Event", false},
    {"targets", "swarm/target", "target", "swarm_msgs/msg/TargetState", false},
};
// Tables that are not a topic's, exported to CSV beside the topics' files.
constexpr std::pair<const char*, const char*> kOtherTables[] = {{"runs", "run"},
                                                                {"agents", "agent"},
                                                                {"faults", "fault"},
                                                                {"publisher_reports", "publisher_report"},
                                                                {"completeness", "completeness"}};

// TEXT columns that hold JSON (the recorder writes them with nlohmann::json), with the JSON
// Schema of their value. MCAP messages carry them as JSON values, CSV files as their text.
std::optional<json> json_column_schema(const std::string& column) {
  const json numbers = {{"type", "array"}, {"items", {{"type", "number"}}}};
  const json ids = {{"type", "array"}, {"items", {{"type", "integer"}}}};
  if (column == "bearings" || column == "state" || column == "covariance" || column == "hessian") return numbers;
  if (column == "recipients" || column == "members") return ids;
  if (column == "targets")
    return json{
        {"type", "array"},
        {"items", {{"type", "object"}, {"properties", {{"agent", {{"type", "integer"}}}, {"position", numbers}}}}}};
  if (column == "detail")
    return json{{"description", "JSON: the event's details (an object for every kind swarm writes)"}};
  return std::nullopt;
}

enum class ColumnType { Integer, Real, Text };
struct Column {
  std::string name;
  ColumnType type = ColumnType::Text;
  bool is_json = false;
};

std::vector<Column> columns_of(sqlite3* db, const std::string& table) {
  std::vector<Column> out;
  Query q(db, "SELECT name, upper(type) FROM pragma_table_info(?) ORDER BY cid");
  q.bind(1, table);
  while (q.next()) {
    Column c;
    c.name = q.s(0);
    const std::string t = q.s(1);
    c.type = t.find("INT") != std::string::npos ? ColumnType::Integer
             : (t.find("REAL") != std::string::npos || t.find("FLOA") != std::string::npos ||
                t.find("DOUB") != std::string::npos)
                 ? ColumnType::Real
                 : ColumnType::Text;
    c.is_json = c.type == ColumnType::Text && json_column_schema(c.name).has_value();
    out.push_back(std::move(c));
  }
  if (out.empty()) throw recorder::DatabaseError("the run database has no table " + table + " (an older schema?)");
  return out;
}

std::string select_all(const std::string& table, const std::vector<Column>& cols, const std::string& order) {
  std::string sql = "SELECT ";
  for (std::size_t i = 0; i < cols.size(); ++i) sql += (i ? ", \"" : "\"") + cols[i].name + "\"";
  return sql + " FROM " + table + " ORDER BY " + order;
}

int column_index(const std::vector<Column>& cols, const char* name) {
  if (!name) return -1;
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i].name == name) return static_cast<int>(i);
  return -1;
}

// Seconds to MCAP nanoseconds (negative or NaN: 0).
std::uint64_t to_ns(double s) {
  if (!(s > 0.0)) return 0;
  const double ns = std::round(s * 1e9);
  return ns >= 1.8e19 ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(ns);
}

// The JSON Schema of a table's messages: a flat object with one property per column.
std::string json_schema(const TopicTable& t, const std::vector<Column>& cols) {
  ordered_json props = ordered_json::object();
  for (const auto& c : cols) {
    if (c.is_json) {
      props[c.name] = *json_column_schema(c.name);
      continue;
    }
    props[c.name] = {{"type", c.type == ColumnType::Integer ? "integer"
                              : c.type == ColumnType::Real  ? "number"
                                                            : "string"}};
  }
  ordered_json s = {
      {"$schema", "http://json-schema.org/draft-07/schema#"},
      {"title", t.schema_name},
      {"description", std::string("A sample of the DDS topic ") + t.topic + ": one row of the run database's table " +
                          t.table + " (docs/RECORDING.md); a NULL column is left out"},
      {"type", "object"},
      {"properties", props}};
  return s.dump();
}

std::map<std::string, std::string> row_text(const Query& q, const std::vector<Column>& cols) {
  std::map<std::string, std::string> m;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const int k = static_cast<int>(i);
    if (q.null(k)) continue;
    m[cols[i].name] = cols[i].type == ColumnType::Real ? csv::number(q.d(k)) : q.s(k);
  }
  return m;
}

// The world's time at a step: the clock's time_s at that step (simulation time in lock-step, wall
// time otherwise: idl/swarm.idl), else step x dt. The samples' own time fields are not used for
// this: events and group messages carry the sender's wall clock, poses the agent's clock.
class SimClock {
 public:
  explicit SimClock(sqlite3* db) {
    Query q(db,
            "SELECT step, min(time_s), min(dt) FROM clock WHERE step IS NOT NULL AND time_s IS NOT NULL GROUP BY step");
    while (q.next()) {
      times_[q.i(0)] = q.d(1);
      if (!q.null(2) && q.d(2) > 0.0) dt_ = q.d(2);
    }
  }
  std::optional<double> at(std::int64_t step) const {
    if (auto it = times_.find(step); it != times_.end()) return it->second;
    if (dt_) return static_cast<double>(step) * *dt_;
    return std::nullopt;
  }

 private:
  std::map<std::int64_t, double> times_;
  std::optional<double> dt_;
};

// One table read in log-time order, for the merge of all topics into one time-ordered file.
struct Cursor {
  const TopicTable* t = nullptr;
  std::vector<Column> cols;
  std::unique_ptr<Query> q;
  int agent_col = -1, step_col = -1, recv_col = -1;
  std::map<std::int64_t, std::uint16_t> channel_of_agent;
  std::uint16_t channel = 0;
  bool has_row = false;
  std::uint64_t log_time = 0;
  void advance() {
    has_row = q->next();
    if (has_row) log_time = recv_col >= 0 && !q->null(recv_col) ? to_ns(q->d(recv_col)) : 0;
  }
};

std::string run_dir_of(const std::string& db_path) {
  const fs::path p = fs::path(db_path).parent_path();
  return p.empty() ? std::string(".") : p.string();
}

std::uint64_t file_size(const std::string& path) {
  std::error_code ec;
  const auto n = fs::file_size(path, ec);
  return ec ? 0 : static_cast<std::uint64_t>(n);
}

}  // namespace

Format parse_format(const std::string& name) {
  if (name == "mcap") return Format::Mcap;
  if (name == "csv") return Format::Csv;
  throw ExportError("unknown export format '" + name + "' (expected mcap or csv)");
}

const char* to_string(Format f) { return f == Format::Mcap ? "mcap" : "csv"; }

nlohmann::json ExportResult::to_json() const {
  json streams_j = json::array();
  for (const auto& s : streams)
    streams_j.push_back({{"name", s.name}, {"table", s.table}, {"topic", s.topic}, {"count", s.count}});
  json j = {{"format", to_string(format)}, {"path", path},   {"bytes", bytes},
            {"messages", messages},        {"files", files}, {"streams", streams_j}};
  if (format == Format::Mcap) j["chunks"] = chunks;
  return j;
}

ExportResult export_mcap(const std::string& run, const ExportOptions& opts) {
  const std::string db_path = recorder::resolve_run_db(run);
  recorder::RunDatabase db(db_path, recorder::RunDatabase::Mode::ReadOnly);
  sqlite3* h = db.handle();
  ExportResult res;
  res.format = Format::Mcap;
  res.path = opts.out.empty() ? (fs::path(run_dir_of(db_path)) / "run.mcap").string() : opts.out;
  const std::string tmp = res.path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw ExportError(res.path + ": cannot be written (" + tmp + " does not open)");
    mcap::Writer w(out, {"", opts.library, opts.chunk_size});
    const SimClock clock(h);

    // Schemas and channels first: one schema per table, one channel per topic (per agent for
    // the per-agent topics), in the order of kTopics.
    std::vector<Cursor> cursors;
    for (const auto& t : kTopics) {
      if (recorder::scalar(h, std::string("SELECT count(*) FROM ") + t.table) == 0) continue;
      Cursor c;
      c.t = &t;
      c.cols = columns_of(h, t.table);
      c.agent_col = t.per_agent ? column_index(c.cols, "agent_id") : -1;
      c.step_col = column_index(c.cols, "step");
      c.recv_col = column_index(c.cols, "recv_wall_s");
      const std::uint16_t schema = w.add_schema(t.schema_name, "jsonschema", json_schema(t, c.cols));
      const std::map<std::string, std::string> meta = {{"dds_topic", t.topic}, {"table", t.table}};
      if (c.agent_col >= 0) {
        Query a(h, std::string("SELECT DISTINCT agent_id FROM ") + t.table + " ORDER BY agent_id");
        while (a.next()) {
          const std::int64_t id = a.i(0);
          auto m = meta;
          m["agent_id"] = std::to_string(id);
          const std::string topic = "/swarm/agent_" + std::to_string(id) + "/" + t.name;
          c.channel_of_agent[id] = w.add_channel(schema, topic, "json", m);
          res.streams.push_back({topic, t.table, t.topic, 0});
        }
      } else {
        const std::string topic = std::string("/") + t.topic;
        c.channel = w.add_channel(schema, topic, "json", meta);
        res.streams.push_back({topic, t.table, t.topic, 0});
      }
      c.q = std::make_unique<Query>(h, select_all(t.table, c.cols, "recv_wall_s, id"));
      cursors.push_back(std::move(c));
    }
    {
      const auto cols = columns_of(h, "runs");
      Query q(h, select_all("runs", cols, "run_id"));
      while (q.next()) w.add_metadata("swarm.run", row_text(q, cols));
    }

    // Messages: every table merged by log time (the recorder's receive time).
    std::map<std::uint16_t, std::uint32_t> sequence;
    for (auto& c : cursors) c.advance();
    for (;;) {
      Cursor* next = nullptr;
      for (auto& c : cursors)
        if (c.has_row && (!next || c.log_time < next->log_time)) next = &c;
      if (!next) break;
      Cursor& c = *next;
      const Query& q = *c.q;
      ordered_json msg = ordered_json::object();
      for (std::size_t i = 0; i < c.cols.size(); ++i) {
        const int k = static_cast<int>(i);
        if (q.null(k)) continue;
        const Column& col = c.cols[i];
        switch (col.type) {
          case ColumnType::Integer: msg[col.name] = q.i(k); break;
          case ColumnType::Real: msg[col.name] = q.d(k); break;
          case ColumnType::Text:
            if (col.is_json) {
              auto v = ordered_json::parse(q.s(k), nullptr, false);
              msg[col.name] = v.is_discarded() ? ordered_json(q.s(k)) : std::move(v);
            } else {
              msg[col.name] = q.s(k);
            }
            break;
        }
      }
      std::uint16_t channel = c.channel;
      if (c.agent_col >= 0) channel = c.channel_of_agent.at(q.i(c.agent_col));
      // publish_time: the world's time at the sample's step, one clock for every channel; the
      // log time without a step or a clock (the specification's rule for an unknown one).
      std::uint64_t publish = c.log_time;
      if (c.step_col >= 0 && !q.null(c.step_col))
        if (const auto t = clock.at(q.i(c.step_col))) publish = to_ns(*t);
      w.write_message(channel, ++sequence[channel], c.log_time, publish,
                      msg.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
      c.advance();
    }
    w.finish();
    out.close();
    if (!out) throw ExportError(tmp + ": write failed");
    const auto& st = w.statistics();
    res.messages = st.message_count;
    res.chunks = st.chunk_count;
    for (auto& s : res.streams) {
      // Channel ids were handed out in the order of res.streams (1, 2, ...).
      const auto id = static_cast<std::uint16_t>(&s - res.streams.data() + 1);
      s.count = st.channel_message_counts.at(id);
    }
  }
  std::error_code ec;
  fs::rename(tmp, res.path, ec);
  if (ec) throw ExportError(res.path + ": " + ec.message());
  res.bytes = file_size(res.path);
  res.files = {res.path};
  return res;
}

ExportResult export_csv(const std::string& run, const ExportOptions& opts) {
  const std::string db_path = recorder::resolve_run_db(run);
  recorder::RunDatabase db(db_path, recorder::RunDatabase::Mode::ReadOnly);
  sqlite3* h = db.handle();
  ExportResult res;
  res.format = Format::Csv;
  res.path = opts.out.empty() ? (fs::path(run_dir_of(db_path)) / "csv").string() : opts.out;
  std::error_code ec;
  fs::create_directories(res.path, ec);
  if (!fs::is_directory(res.path)) throw ExportError(res.path + ": not a folder that can be created");

  const auto write_table = [&](const std::string& table, const std::string& name, const std::string& topic) {
    const auto cols = columns_of(h, table);
    const std::string path = (fs::path(res.path) / (name + ".csv")).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw ExportError(path + ": cannot be written");
    for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << csv::field(cols[i].name);
    out << '\n';
    Query q(h, select_all(table, cols, "rowid"));
    std::uint64_t rows = 0;
    std::string line;
    while (q.next()) {
      line.clear();
      for (std::size_t i = 0; i < cols.size(); ++i) {
        const int k = static_cast<int>(i);
        if (i) line += ',';
        if (q.null(k)) continue;  // empty field: NaN/None in pandas
        // REAL: the shortest exact text; INTEGER and TEXT: SQLite's own text of the value.
        line += cols[i].type == ColumnType::Real ? csv::number(q.d(k)) : csv::field(q.s(k));
      }
      line += '\n';
      out << line;
      ++rows;
    }
    out.close();
    if (!out) throw ExportError(path + ": write failed");
    res.streams.push_back({name + ".csv", table, topic, rows});
    res.files.push_back(path);
    res.bytes += file_size(path);
    if (!topic.empty()) res.messages += rows;
  };
  for (const auto& t : kTopics) write_table(t.table, t.name, t.topic);
  for (const auto& [table, name] : kOtherTables) write_table(table, name, "");
  return res;
}

ExportResult export_run(const std::string& run, Format format, const ExportOptions& opts) {
  return format == Format::Mcap ? export_mcap(run, opts) : export_csv(run, opts);
}

}  // namespace swarm::exporter
