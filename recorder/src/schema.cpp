// The schema of a run database. Documented, with example queries, in docs/RECORDING.md; keep the
// two in step (and bump kSchemaVersion on a change).
#include "swarm/recorder/run_database.hpp"

namespace swarm::recorder {

const std::string& schema_sql() {
  static const std::string sql = R"SQL(
CREATE TABLE runs (
  run_id INTEGER PRIMARY KEY,
  scenario_name TEXT, scenario_text TEXT, seed INTEGER, command_line TEXT,
  swarm_version TEXT, dds_version TEXT, sqlite_version TEXT,
  started_wall_s REAL, ended_wall_s REAL, end_reason TEXT);
CREATE TABLE agents (
  agent_id INTEGER NOT NULL, incarnation INTEGER NOT NULL,
  first_step INTEGER, last_step INTEGER, first_wall_s REAL, last_wall_s REAL,
  PRIMARY KEY (agent_id, incarnation));
CREATE TABLE poses (
  id INTEGER PRIMARY KEY, agent_id INTEGER NOT NULL, incarnation INTEGER NOT NULL, step INTEGER NOT NULL,
  time_s REAL, x REAL, y REAL, z REAL, vx REAL, vy REAL, vz REAL, heading REAL,
  mode TEXT, group_id INTEGER, writer TEXT, recv_wall_s REAL);
CREATE TABLE readings (
  id INTEGER PRIMARY KEY, agent_id INTEGER NOT NULL, incarnation INTEGER NOT NULL, step INTEGER NOT NULL,
  deliver_step INTEGER, x REAL, y REAL, z REAL, value REAL, bearings TEXT,
  taken_time_s REAL, delivered_time_s REAL, latency_ms REAL, dropped INTEGER,
  writer TEXT, recv_wall_s REAL);
CREATE TABLE measurements (
  id INTEGER PRIMARY KEY, agent_id INTEGER NOT NULL, step INTEGER NOT NULL,
  x REAL, y REAL, z REAL, value REAL, noise_variance REAL, group_id INTEGER, bearings TEXT,
  writer TEXT, recv_wall_s REAL);
CREATE TABLE clock (
  id INTEGER PRIMARY KEY, world_id INTEGER, step INTEGER, time_s REAL, dt REAL, live_agents INTEGER,
  lockstep INTEGER, stop INTEGER, reason TEXT, writer TEXT, recv_wall_s REAL);
CREATE TABLE group_messages (
  id INTEGER PRIMARY KEY, sender INTEGER, seq INTEGER, kind TEXT, request_id INTEGER, group_id INTEGER,
  epoch INTEGER, recipients TEXT, members TEXT, n_min INTEGER, step INTEGER, time_s REAL, reason TEXT,
  writer TEXT, recv_wall_s REAL);
CREATE TABLE group_states (
  id INTEGER PRIMARY KEY, group_id INTEGER NOT NULL, epoch INTEGER, members TEXT, n_members INTEGER,
  estimator_id INTEGER, n_min INTEGER, formed_step INTEGER, step INTEGER, dissolved INTEGER,
  change TEXT, reason TEXT, writer TEXT, recv_wall_s REAL);
CREATE TABLE estimates (
  id INTEGER PRIMARY KEY, group_id INTEGER NOT NULL, step INTEGER NOT NULL, estimator_id INTEGER, epoch INTEGER,
  cx REAL, cy REAL, cz REAL, value REAL, gx REAL, gy REAL, gz REAL,
  state TEXT, covariance TEXT, covariance_trace REAL, hessian TEXT, targets TEXT, snr REAL, filter TEXT,
  writer TEXT, recv_wall_s REAL);
CREATE TABLE switches (
  id INTEGER PRIMARY KEY, agent_id INTEGER NOT NULL, step INTEGER NOT NULL, from_mode TEXT, to_mode TEXT,
  n_min INTEGER, x REAL, y REAL, z REAL, reason TEXT, writer TEXT, recv_wall_s REAL);
CREATE TABLE events (
  id INTEGER PRIMARY KEY, source_id INTEGER, seq INTEGER, step INTEGER, time_s REAL, component TEXT,
  kind TEXT, severity INTEGER, detail TEXT, writer TEXT, recv_wall_s REAL);
CREATE TABLE faults (
  id INTEGER PRIMARY KEY, origin TEXT NOT NULL, step INTEGER, kind TEXT, target TEXT, detail TEXT,
  event_id INTEGER REFERENCES events(id));
CREATE TABLE targets (
  id INTEGER PRIMARY KEY, target_id INTEGER, step INTEGER, x REAL, y REAL, z REAL, vx REAL, vy REAL, vz REAL,
  writer TEXT, recv_wall_s REAL);
CREATE TABLE publisher_reports (
  id INTEGER PRIMARY KEY, process TEXT, pid INTEGER, topic TEXT, written INTEGER, received INTEGER,
  dropped INTEGER, recv_wall_s REAL);
CREATE TABLE completeness (
  topic TEXT, process TEXT, published INTEGER, recorded INTEGER, missing INTEGER, status TEXT,
  PRIMARY KEY (topic, process));
CREATE INDEX poses_agent_step ON poses(agent_id, step);
CREATE INDEX poses_step ON poses(step);
CREATE INDEX readings_agent_step ON readings(agent_id, step);
CREATE INDEX measurements_agent_step ON measurements(agent_id, step);
CREATE INDEX group_messages_group ON group_messages(group_id, step);
CREATE INDEX group_states_group_step ON group_states(group_id, step);
CREATE INDEX estimates_group_step ON estimates(group_id, step);
CREATE INDEX switches_agent_step ON switches(agent_id, step);
CREATE INDEX events_kind_step ON events(kind, step);
CREATE INDEX events_step ON events(step);
)SQL";
  return sql;
}

}  // namespace swarm::recorder
