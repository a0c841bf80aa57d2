#pragma once
// `swarm check`: invariants over a recorded run (RUN_DIR/run.db, docs/RECORDING.md).
//   agent_in_two_groups   an agent is a member of two live groups after the same step
//   group_below_min       a live group has fewer members than its N_min and neither an event nor
//                         the announcement itself says why
//   reading_before_taken  a reading delivered (deliver_step / delivered time) before it was taken
//   step_not_monotonic    an agent's pose steps go back within one incarnation
//   fault_without_event   a fault the run planned has no fault event recorded
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/recorder/integrity.hpp"

struct sqlite3;

namespace swarm::check {

struct Violation {
  std::string kind;     // one of kViolationKinds
  std::string message;  // one line, names the agent / group / step
  std::uint64_t step = 0;
};

inline const std::vector<std::string>& violation_kinds() {
  static const std::vector<std::string> k = {"agent_in_two_groups", "group_below_min", "reading_before_taken",
                                             "step_not_monotonic", "fault_without_event"};
  return k;
}

// Samples a process of the run rejected at ingress (docs/SECURITY.md), from its
// `sample_rejected` events (one per writer and reason) or its final `samples_rejected` count.
struct Rejected {
  std::string process;  // who rejected them (the event's writer)
  std::string topic, writer, reason;
  std::uint64_t count = 0;
};

// The invariants of a run and what the database let the check see.
struct Judgement {
  std::vector<Violation> violations;
  std::vector<Rejected> rejected;
  // integrity.finished false: the violations are those of the steps recorded (up to
  // integrity.last_step); the rest of the run was not recorded, so it cannot be called clean.
  recorder::Integrity integrity;
};
// Checks a run folder or a run.db. Throws recorder::DatabaseError if there is no database or
// one that cannot be judged (recorder::inspect: damaged, truncated, a newer schema, no run row,
// rows that do not parse).
Judgement judge_run(const std::string& run_db_or_dir);
// judge_run's violations.
std::vector<Violation> check_run(const std::string& run_db_or_dir);
// Checks an open run database.
std::vector<Violation> check_database(sqlite3* db);
// The rejected samples an open run database records.
std::vector<Rejected> rejected_samples(sqlite3* db);

// {"violations": N, "by_kind": {kind: n}, "list": [{kind, step, message}]}
nlohmann::json to_json(const std::vector<Violation>& v);
// to_json(j.violations), "rejected": {"total", "list": [{process, topic, writer, reason, count}]}
// and "database": recorder::to_json(j.integrity).
nlohmann::json to_json(const Judgement& j);

}  // namespace swarm::check
