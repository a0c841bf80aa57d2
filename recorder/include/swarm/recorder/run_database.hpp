#pragma once
// The database of one run (RUN_DIR/run.db, SQLite): every sample of every topic, the run's
// scenario text, seed, versions and command line, and what each publisher said it wrote.
// Pure of DDS: the recorder process (recorder/main.cpp) feeds it msg::* structs; tests and the
// benchmark feed it directly. Schema and example queries: docs/RECORDING.md.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "swarm/messages.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace swarm::recorder {

class DatabaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Version of the schema below; stored in PRAGMA user_version.
inline constexpr int kSchemaVersion = 1;
// The CREATE statements of a run database (tables, the faults view's source table, indexes).
const std::string& schema_sql();

// The run itself (one row of `runs`).
struct RunInfo {
  std::string scenario_name;
  std::string scenario_text;
  std::uint64_t seed = 0;
  std::string command_line;
  std::string swarm_version;
  std::string dds_version;
  double started_wall_s = 0.0;
};

// The process a sample comes from, by the same names the processes use in their reports
// ("agent-<id>", "field_service"), derived from the sample's own fields.
std::string writer_of(const msg::Pose& m);
std::string writer_of(const msg::Reading& m);
std::string writer_of(const msg::Measurement& m);
std::string writer_of(const msg::Clock& m);
std::string writer_of(const msg::GroupMessage& m);
std::string writer_of(const msg::GroupState& m);
std::string writer_of(const msg::GroupEstimate& m);
std::string writer_of(const msg::SwitchRequest& m);
std::string writer_of(const msg::Event& m);
std::string writer_of(const msg::TargetState& m);

// One (topic, process) pair of the loss check.
struct Completeness {
  std::string topic;
  std::string process;
  std::int64_t published = -1;  // what the process reported it wrote; -1: no report
  std::uint64_t recorded = 0;   // rows stored
  std::string status;           // "complete", "missing", "extra", "no_report"
  std::uint64_t missing() const {
    return published > static_cast<std::int64_t>(recorded) ? static_cast<std::uint64_t>(published) - recorded : 0;
  }
};

// Per (topic, process) reported write count from outside the database (e.g. the processes'
// RUN_DIR/<name>.report.json files): topic -> process -> written.
using ReportedCounts = std::map<std::string, std::map<std::string, std::uint64_t>>;

class RunDatabase {
 public:
  enum class Mode { Create, Open, ReadOnly };
  struct Options {
    std::size_t batch_rows = 10000;                 // commit after this many rows ...
    std::chrono::milliseconds batch_interval{100};  // ... or this long after the batch began
  };

  // Create: a new database (the file must not exist; parent folder must). Open: an existing
  // one, for writing. ReadOnly: an existing one. Throws DatabaseError.
  RunDatabase(const std::string& path, Mode mode, Options opts);
  explicit RunDatabase(const std::string& path, Mode mode = Mode::ReadOnly) : RunDatabase(path, mode, Options{}) {}
  ~RunDatabase();  // commits the open batch
  RunDatabase(const RunDatabase&) = delete;
  RunDatabase& operator=(const RunDatabase&) = delete;

  void begin_run(const RunInfo& info);
  void end_run(double ended_wall_s, const std::string& reason);

  // One row per sample. recv_wall_s: when the recorder took it (wall seconds). A Pose also
  // maintains `agents` (one row per agent incarnation).
  void add(const msg::Pose& m, double recv_wall_s = 0.0, const std::string& writer = {});
  void add(const msg::Reading& m, double recv_wall_s = 0.0, const std::string& writer = {});
  void add(const msg::Measurement& m, double recv_wall_s = 0.0, const std::string& writer = {});
  void add(const msg::Clock& m, double recv_wall_s = 0.0, const std::string& writer = {});
  void add(const msg::GroupMessage& m, double recv_wall_s = 0.0, const std::string& writer = {});
  void add(const msg::GroupState& m, double recv_wall_s = 0.0, const std::string& writer = {});
  void add(const msg::GroupEstimate& m, double recv_wall_s = 0.0, const std::string& writer = {});
  void add(const msg::SwitchRequest& m, double recv_wall_s = 0.0, const std::string& writer = {});
  void add(const msg::Event& m, double recv_wall_s = 0.0,
           const std::string& writer = {});  // kinds "fault*" also go to `faults`
  void add(const msg::TargetState& m, double recv_wall_s = 0.0, const std::string& writer = {});
  void add(const msg::PublisherReport& m, double recv_wall_s = 0.0);
  // A fault the run planned to inject (e.g. from the scenario's faults: list); `swarm check`
  // expects an event for each.
  void add_planned_fault(msg::Step step, const std::string& kind, const std::string& target,
                         const std::string& detail_json = "{}");

  // Commits the open batch (a no-op without one). add() commits by itself per Options.
  void flush();
  // Commits the open batch if it is older than Options::batch_interval (call it when idle).
  void tick();

  // Loss check: compares the rows stored per (topic, writer) with the publisher_reports table
  // (and `extra`, for topics the PublisherReports leave out), stores the result in the
  // `completeness` table (replacing an earlier one) and returns it.
  std::vector<Completeness> check_completeness(const ReportedCounts& extra = {});

  // Rows stored through this object per (topic, writer).
  const std::map<std::pair<std::string, std::string>, std::uint64_t>& counts() const { return counts_; }
  std::uint64_t rows() const { return rows_; }
  std::uint64_t commits() const { return commits_; }
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

 private:
  sqlite3_stmt* prepare(const char* sql);
  void exec(const char* sql);
  void before_row();
  void after_row(const char* topic, const std::string& writer);
  void bind_text(sqlite3_stmt* s, int i, const std::string& v);
  void step_reset(sqlite3_stmt* s);
  // Runs the cached statement `sql` with the values bound in order (a Vec3 binds 3 columns,
  // an empty optional binds NULL).
  template <typename... A>
  void insert(const char* sql, const A&... values) {
    sqlite3_stmt* s = prepare(sql);
    int i = 1;
    ((i = bind(s, i, values)), ...);
    step_reset(s);
  }
  int bind(sqlite3_stmt* s, int i, const std::string& v);
  int bind(sqlite3_stmt* s, int i, const char* v);
  int bind(sqlite3_stmt* s, int i, double v);
  int bind(sqlite3_stmt* s, int i, bool v);
  int bind(sqlite3_stmt* s, int i, const Vec3& v);
  int bind_int(sqlite3_stmt* s, int i, std::int64_t v);
  template <typename T>
  requires std::is_integral_v<T>
  int bind(sqlite3_stmt* s, int i, T v) { return bind_int(s, i, static_cast<std::int64_t>(v)); }
  template <typename T>
  int bind(sqlite3_stmt* s, int i, const std::optional<T>& v) {
    return v ? bind(s, i, *v) : bind_null(s, i);
  }
  int bind_null(sqlite3_stmt* s, int i);
  void write_agents();

  struct AgentSpan {
    msg::Step first_step = 0, last_step = 0;
    double first_wall_s = 0.0, last_wall_s = 0.0;
    bool dirty = false;
  };

  sqlite3* db_ = nullptr;
  std::string path_;
  Options opts_;
  bool read_only_ = false;
  bool in_tx_ = false;
  std::chrono::steady_clock::time_point tx_started_;
  std::size_t tx_rows_ = 0;
  std::uint64_t rows_ = 0, commits_ = 0;
  std::int64_t run_id_ = 0;
  std::map<std::pair<std::string, std::string>, std::uint64_t> counts_;
  std::map<const char*, sqlite3_stmt*> stmts_;                           // by the address of the SQL literal
  std::map<std::pair<std::uint32_t, std::uint32_t>, AgentSpan> agents_;  // (agent, incarnation)
};

// The database of a run given a run folder (its run.db) or the database file itself. Throws
// DatabaseError when there is none.
std::string resolve_run_db(const std::string& run_db_or_dir);

// Reads every RUN_DIR/*.report.json ({"process": NAME, "topics": {TOPIC: {"written": N}}}) into
// ReportedCounts; files that do not parse are skipped.
ReportedCounts read_report_files(const std::string& run_dir);

// {"recorded_everything": bool, "rows": [...], "missing": ["N of TOPIC from PROCESS", ...]}
nlohmann::json completeness_json(const std::vector<Completeness>& rows);

}  // namespace swarm::recorder
