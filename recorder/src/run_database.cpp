// RunDatabase: prepared statements inside batched transactions, WAL journal (a killed writer
// leaves the last committed batch readable; see docs/RECORDING.md, "Crash safety").
#include "swarm/recorder/run_database.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>

namespace swarm::recorder {
namespace {

std::string ids_json(const std::vector<std::uint32_t>& v) { return nlohmann::json(v).dump(); }
std::string doubles_json(const std::vector<double>& v) { return nlohmann::json(v).dump(); }
std::string agent_name(std::uint32_t id) { return "agent-" + std::to_string(id); }
std::optional<std::string> json_or_null(const std::vector<double>& v) {
  return v.empty() ? std::nullopt : std::optional<std::string>(doubles_json(v));
}

}  // namespace

std::string writer_of(const msg::Pose& m) { return agent_name(m.agent_id); }
std::string writer_of(const msg::Reading&) { return "field_service"; }
std::string writer_of(const msg::Measurement& m) { return agent_name(m.agent_id); }
std::string writer_of(const msg::Clock&) { return "field_service"; }
std::string writer_of(const msg::GroupMessage& m) { return agent_name(m.sender); }
std::string writer_of(const msg::GroupState& m) { return agent_name(m.estimator_id); }
std::string writer_of(const msg::GroupEstimate& m) { return agent_name(m.estimator_id); }
std::string writer_of(const msg::SwitchRequest& m) { return agent_name(m.agent_id); }
std::string writer_of(const msg::Event& m) {
  // Agents use source_id = id + 1 (0 is the field service); other components name themselves.
  if (m.component == "agent" && m.source_id > 0) return agent_name(m.source_id - 1);
  if (m.component == "field_service" || (m.component.empty() && m.source_id == 0)) return "field_service";
  return m.component;
}
std::string writer_of(const msg::TargetState&) { return "field_service"; }

RunDatabase::RunDatabase(const std::string& path, Mode mode, Options opts) : path_(path), opts_(opts) {
  read_only_ = mode == Mode::ReadOnly;
  if (mode == Mode::Create && std::filesystem::exists(path)) throw DatabaseError(path + ": already exists");
  if (mode != Mode::Create && !std::filesystem::exists(path)) throw DatabaseError(path + ": no such database");
  const int flags = mode == Mode::ReadOnly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string err = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw DatabaseError(path + ": " + err);
  }
  sqlite3_busy_timeout(db_, 2000);
  // A page cache large enough for the indexes' hot pages of a long run (64 MB at most).
  sqlite3_exec(db_, "PRAGMA cache_size=-65536", nullptr, nullptr, nullptr);
  try {
    if (mode == Mode::Create) {
      exec("PRAGMA journal_mode=WAL");
      exec("PRAGMA synchronous=NORMAL");
      exec("BEGIN");
      exec(schema_sql().c_str());
      exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
      exec("COMMIT");
    } else {
      sqlite3_stmt* s = nullptr;
      const int prc = sqlite3_prepare_v2(db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='runs'",
                                         -1, &s, nullptr);
      const int src = prc == SQLITE_OK ? sqlite3_step(s) : prc;
      const bool ok = src == SQLITE_ROW && sqlite3_column_int(s, 0) == 1;
      sqlite3_finalize(s);
      if (src != SQLITE_ROW)  // not a database, or one cut short before its schema's pages
        throw DatabaseError(path + ": cannot be read as SQLite, truncated or damaged (" + sqlite3_errmsg(db_) + ")");
      if (!ok) throw DatabaseError(path + ": not a swarm run database (no `runs` table)");
      sqlite3_stmt* v = nullptr;
      int version = 0;
      if (sqlite3_prepare_v2(db_, "PRAGMA user_version", -1, &v, nullptr) == SQLITE_OK && sqlite3_step(v) == SQLITE_ROW)
        version = sqlite3_column_int(v, 0);
      sqlite3_finalize(v);
      if (version > kSchemaVersion)
        throw DatabaseError(path + ": schema version " + std::to_string(version) + " is newer than this swarm's (" +
                            std::to_string(kSchemaVersion) + "): read it with the swarm that recorded it");
      if (mode == Mode::Open) exec("PRAGMA synchronous=NORMAL");
      sqlite3_stmt* r = nullptr;
      sqlite3_prepare_v2(db_, "SELECT max(run_id) FROM runs", -1, &r, nullptr);
      if (r && sqlite3_step(r) == SQLITE_ROW) run_id_ = sqlite3_column_int64(r, 0);
      sqlite3_finalize(r);
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

RunDatabase::~RunDatabase() {
  try {
    flush();
  } catch (...) {}
  for (auto& [sql, s] : stmts_) sqlite3_finalize(s);
  sqlite3_close(db_);
}

void RunDatabase::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw DatabaseError(path_ + ": " + msg);
  }
}

sqlite3_stmt* RunDatabase::prepare(const char* sql) {
  auto it = stmts_.find(sql);
  if (it != stmts_.end()) return it->second;
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK)
    throw DatabaseError(path_ + ": " + sqlite3_errmsg(db_) + " in: " + sql);
  stmts_.emplace(sql, s);
  return s;
}

void RunDatabase::bind_text(sqlite3_stmt* s, int i, const std::string& v) {
  sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

int RunDatabase::bind(sqlite3_stmt* s, int i, const std::string& v) {
  bind_text(s, i, v);
  return i + 1;
}
int RunDatabase::bind(sqlite3_stmt* s, int i, const char* v) {
  sqlite3_bind_text(s, i, v, -1, SQLITE_TRANSIENT);
  return i + 1;
}
int RunDatabase::bind(sqlite3_stmt* s, int i, double v) {
  sqlite3_bind_double(s, i, v);
  return i + 1;
}
int RunDatabase::bind(sqlite3_stmt* s, int i, bool v) { return bind_int(s, i, v ? 1 : 0); }
int RunDatabase::bind(sqlite3_stmt* s, int i, const Vec3& v) {
  for (int k = 0; k < 3; ++k) sqlite3_bind_double(s, i + k, v[k]);
  return i + 3;
}
int RunDatabase::bind_int(sqlite3_stmt* s, int i, std::int64_t v) {
  sqlite3_bind_int64(s, i, v);
  return i + 1;
}
int RunDatabase::bind_null(sqlite3_stmt* s, int i) {
  sqlite3_bind_null(s, i);
  return i + 1;
}

void RunDatabase::step_reset(sqlite3_stmt* s) {
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  if (rc != SQLITE_DONE && rc != SQLITE_ROW) throw DatabaseError(path_ + ": " + sqlite3_errmsg(db_));
}

void RunDatabase::before_row() {
  if (read_only_) throw DatabaseError(path_ + ": opened read-only");
  if (!in_tx_) {
    exec("BEGIN");
    in_tx_ = true;
    tx_started_ = std::chrono::steady_clock::now();
    tx_rows_ = 0;
  }
}

void RunDatabase::after_row(const char* topic, const std::string& writer) {
  ++rows_;
  ++tx_rows_;
  if (topic) ++counts_[{topic, writer}];
  if (tx_rows_ >= opts_.batch_rows || std::chrono::steady_clock::now() - tx_started_ >= opts_.batch_interval) flush();
}

void RunDatabase::flush() {
  if (!in_tx_) return;
  write_agents();
  exec("COMMIT");
  in_tx_ = false;
  ++commits_;
}

void RunDatabase::write_agents() {
  for (auto& [key, span] : agents_) {
    if (!span.dirty) continue;
    insert(
        "INSERT INTO agents (agent_id, incarnation, first_step, last_step, first_wall_s, last_wall_s)"
        " VALUES (?,?,?,?,?,?) ON CONFLICT (agent_id, incarnation) DO UPDATE SET"
        " last_step = max(last_step, excluded.last_step), last_wall_s = excluded.last_wall_s",
        key.first, key.second, span.first_step, span.last_step, span.first_wall_s, span.last_wall_s);
    span.dirty = false;
  }
}

void RunDatabase::tick() {
  if (in_tx_ && std::chrono::steady_clock::now() - tx_started_ >= opts_.batch_interval) flush();
}

void RunDatabase::begin_run(const RunInfo& info) {
  before_row();
  insert(
      "INSERT INTO runs (scenario_name, scenario_text, seed, command_line, swarm_version, dds_version, sqlite_version,"
      " started_wall_s) VALUES (?,?,?,?,?,?,?,?)",
      info.scenario_name, info.scenario_text, info.seed, info.command_line, info.swarm_version, info.dds_version,
      std::string(sqlite3_libversion()), info.started_wall_s);
  run_id_ = sqlite3_last_insert_rowid(db_);
  after_row(nullptr, "");
  flush();  // the run row is there even if the recorder dies at once
}

void RunDatabase::end_run(double ended_wall_s, const std::string& reason) {
  before_row();
  insert("UPDATE runs SET ended_wall_s = ?, end_reason = ? WHERE run_id = ?", ended_wall_s, reason, run_id_);
  after_row(nullptr, "");
  flush();
}

void RunDatabase::add(const msg::Pose& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  insert(
      "INSERT INTO poses (agent_id, incarnation, step, time_s, x, y, z, vx, vy, vz, heading, mode, group_id, writer,"
      " recv_wall_s) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
      m.agent_id, m.incarnation, m.step, m.time_s, m.position, m.velocity, m.heading, msg::to_string(m.mode),
      m.group_id, w, recv);
  // `agents` is written at each commit from this summary (one upsert per agent per batch).
  auto [it, fresh] = agents_.try_emplace({m.agent_id, m.incarnation});
  AgentSpan& span = it->second;
  if (fresh) {
    span.first_step = span.last_step = m.step;
    span.first_wall_s = recv;
  }
  span.last_step = std::max(span.last_step, m.step);
  span.last_wall_s = recv;
  span.dirty = true;
  after_row("swarm/pose", w);
}

void RunDatabase::add(const msg::Reading& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  insert(
      "INSERT INTO readings (agent_id, incarnation, step, deliver_step, x, y, z, value, bearings, taken_time_s,"
      " delivered_time_s, latency_ms, dropped, writer, recv_wall_s) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
      m.agent_id, m.incarnation, m.step, m.deliver_step, m.position, m.value, json_or_null(m.bearings), m.taken_time_s,
      m.delivered_time_s, m.latency_ms, m.dropped, w, recv);
  after_row("swarm/reading", w);
}

void RunDatabase::add(const msg::Measurement& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  insert(
      "INSERT INTO measurements (agent_id, step, x, y, z, value, noise_variance, group_id, bearings, writer,"
      " recv_wall_s) VALUES (?,?,?,?,?,?,?,?,?,?,?)",
      m.agent_id, m.step, m.position, m.value, m.noise_variance, m.group_id, json_or_null(m.bearings), w, recv);
  after_row("swarm/measurement", w);
}

void RunDatabase::add(const msg::Clock& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  insert(
      "INSERT INTO clock (world_id, step, time_s, dt, live_agents, lockstep, stop, reason, writer, recv_wall_s)"
      " VALUES (?,?,?,?,?,?,?,?,?,?)",
      m.world_id, m.step, m.time_s, m.dt, m.live_agents, m.lockstep, m.stop, m.reason, w, recv);
  after_row("swarm/clock", w);
}

void RunDatabase::add(const msg::GroupMessage& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  insert(
      "INSERT INTO group_messages (sender, seq, kind, request_id, group_id, epoch, recipients, members, n_min, step,"
      " time_s, reason, writer, recv_wall_s) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
      m.sender, m.seq, msg::to_string(m.kind), m.request_id, m.group_id, m.epoch, ids_json(m.recipients),
      ids_json(m.members), m.n_min, m.step, m.time_s, m.reason, w, recv);
  after_row("swarm/group/msg", w);
}

void RunDatabase::add(const msg::GroupState& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  insert(
      "INSERT INTO group_states (group_id, epoch, members, n_members, estimator_id, n_min, formed_step, step,"
      " dissolved, change, reason, writer, recv_wall_s) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)",
      m.group_id, m.epoch, ids_json(m.members), m.members.size(), m.estimator_id, m.n_min, m.formed_step, m.step,
      m.dissolved, m.change, m.reason, w, recv);
  after_row("swarm/group/state", w);
}

void RunDatabase::add(const msg::GroupEstimate& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  // Trace of P: the diagonal of the row-major dim x dim matrix (dim = |state|, or sqrt of |P|).
  std::size_t dim = m.state.size();
  if (dim * dim != m.covariance.size()) {
    dim = 0;
    while ((dim + 1) * (dim + 1) <= m.covariance.size()) ++dim;
  }
  std::optional<double> trace;
  if (dim > 0) {
    trace = 0.0;
    for (std::size_t i = 0; i < dim; ++i) *trace += m.covariance[i * dim + i];
  }
  nlohmann::json targets = nlohmann::json::array();
  for (const auto& t : m.targets)
    targets.push_back({{"agent", t.agent_id}, {"position", {t.position.x(), t.position.y(), t.position.z()}}});
  insert(
      "INSERT INTO estimates (group_id, step, estimator_id, epoch, cx, cy, cz, value, gx, gy, gz, state, covariance,"
      " covariance_trace, hessian, targets, snr, filter, writer, recv_wall_s)"
      " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
      m.group_id, m.step, m.estimator_id, m.epoch, m.center, m.value, m.gradient, doubles_json(m.state),
      doubles_json(m.covariance), trace, doubles_json(m.hessian), targets.dump(), m.snr, m.filter, w, recv);
  after_row("swarm/group/estimate", w);
}

void RunDatabase::add(const msg::SwitchRequest& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  insert(
      "INSERT INTO switches (agent_id, step, from_mode, to_mode, n_min, x, y, z, reason, writer, recv_wall_s)"
      " VALUES (?,?,?,?,?,?,?,?,?,?,?)",
      m.agent_id, m.step, msg::to_string(m.from), msg::to_string(m.to), m.n_min, m.position, m.reason, w, recv);
  after_row("swarm/switch", w);
}

void RunDatabase::add(const msg::Event& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  insert(
      "INSERT INTO events (source_id, seq, step, time_s, component, kind, severity, detail, writer, recv_wall_s)"
      " VALUES (?,?,?,?,?,?,?,?,?,?)",
      m.source_id, m.seq, m.step, m.time_s, m.component, m.kind, m.severity, m.detail, w, recv);
  if (m.kind.rfind("fault", 0) == 0) {
    const std::int64_t event_id = sqlite3_last_insert_rowid(db_);
    // detail {"fault": KIND, "target": NAME, ...} (docs/RECORDING.md, "Faults").
    const auto d = nlohmann::json::parse(m.detail, nullptr, false);
    std::string kind = m.kind, target;
    if (d.is_object()) {
      if (d.contains("fault") && d["fault"].is_string()) kind = d["fault"].get<std::string>();
      if (d.contains("target")) target = d["target"].is_string() ? d["target"].get<std::string>() : d["target"].dump();
    }
    insert("INSERT INTO faults (origin, step, kind, target, detail, event_id) VALUES ('event',?,?,?,?,?)", m.step, kind,
           target, m.detail, event_id);
  }
  after_row("swarm/event", w);
}

void RunDatabase::add(const msg::TargetState& m, double recv, const std::string& writer) {
  before_row();
  const std::string w = writer.empty() ? writer_of(m) : writer;
  insert("INSERT INTO targets (target_id, step, x, y, z, vx, vy, vz, writer, recv_wall_s) VALUES (?,?,?,?,?,?,?,?,?,?)",
         m.target_id, m.step, m.position, m.velocity, w, recv);
  after_row("swarm/target", w);
}

void RunDatabase::add(const msg::PublisherReport& m, double recv) {
  before_row();
  for (const auto& c : m.counts)
    insert(
        "INSERT INTO publisher_reports (process, pid, topic, written, received, dropped, recv_wall_s)"
        " VALUES (?,?,?,?,?,?,?)",
        m.process, m.pid, c.topic, c.written, c.received, c.dropped, recv);
  after_row("swarm/report", m.process);
}

void RunDatabase::add_planned_fault(msg::Step step, const std::string& kind, const std::string& target,
                                    const std::string& detail_json) {
  before_row();
  insert("INSERT INTO faults (origin, step, kind, target, detail) VALUES ('plan',?,?,?,?)", step, kind, target,
         detail_json);
  after_row(nullptr, "");
}

std::string resolve_run_db(const std::string& run_db_or_dir) {
  namespace fs = std::filesystem;
  const fs::path p(run_db_or_dir);
  if (fs::is_directory(p)) {
    if (fs::is_regular_file(p / "run.db")) return (p / "run.db").string();
    throw DatabaseError(run_db_or_dir + ": no run.db in this folder (was the run recorded?)");
  }
  if (fs::is_regular_file(p)) return p.string();
  throw DatabaseError(run_db_or_dir + ": no such run folder or database");
}

}  // namespace swarm::recorder
