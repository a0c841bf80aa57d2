#pragma once
// The run's summary and verdict, built from what was planned, what the launcher's observer saw,
// what the processes wrote in their reports and how they ended: pure (no DDS, no files, no clock),
// so that its rules are tested without a run (tests/launcher/summary_test.cpp).
#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "launch_plan.hpp"
#include "observer.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/launcher/supervisor.hpp"
#include "swarm/mission/referee.hpp"

namespace swarm::launcher {

// What the launcher's observer saw, copied at the end of the run.
struct Observed {
  msg::Step step = 0;
  bool stopped = false;
  std::string stop_reason;
  std::map<msg::AgentId, msg::Pose> poses;
  std::vector<msg::SwitchRequest> switches;
  std::map<msg::GroupId, GroupRecord> groups;
  std::vector<msg::Event> events;
  std::vector<std::string> violations;
  std::optional<double> all_ready_at;
  std::size_t agents_ready = 0;        // agents that reported seeing every other (agent_ready events)
  nlohmann::json mirrored;             // ROS 2 naming: {poses, readings, estimates} written; else null
  nlohmann::json launcher_rejections;  // the observer's own ingress rejections (runtime::rejections_json)
};
Observed observed(Observer& obs);

// What the processes wrote (null where a report is missing or unreadable).
struct Reports {
  nlohmann::json field;                // field_service.report.json
  std::vector<nlohmann::json> agents;  // agent-I.report.json, by id
  nlohmann::json recorder;             // recorder.report.json
  nlohmann::json recorded;             // report::after_run's object
};
Reports read_reports(const std::string& run_dir, int agents);

// How the run ended, and what only the environment knows.
struct Ending {
  bool interrupted = false;
  bool aborted = false;                           // an agent exited and the scenario says on_agent_exit: abort
  bool none_started = false;                      // every agent process exited before the world's first step
  std::vector<std::string> failures;              // processes that ended badly, not by an injected fault
  std::vector<std::string> lost;                  // what the run's record lost (recording_losses)
  std::map<std::string, pid_t> pids;              // "agent-3" -> its (last) process's pid; a pack's agents: the pack's
  std::map<std::string, std::string> pack_of;     // "agent-17" -> "pack-16" (pack mode; not after a restart)
  std::map<std::string, std::string> containers;  // "agent-3" -> its current container (container runs)
  std::string run_dir;
  int domain = 0;
  double wall_time_s = 0.0;
  nlohmann::json security;  // {"mode": "plain"}, or secure mode's credentials
};

// The summary (`swarm run --json`, RUN_DIR/summary.json) and the exit code: 130 interrupted; 0 when
// the mission succeeded (converged, or a tracking or level-surface run ran its course to
// max_steps) and the record lost nothing; else 1.
RunOutcome build_summary(const LaunchPlan& plan, const mission::Referee& referee, const Observed& seen,
                         const Reports& reports, const Ending& end);

// How the run takes a process's exit while it runs: a clean exit and an exit an injected fault
// caused are no failure; any other is, and an agent's aborts the run when the scenario says
// on_agent_exit: abort (the field service's never does: its end is the mission's).
struct ExitVerdict {
  bool failure = false;
  bool abort = false;
  std::string what;  // "agent-2 (pid 4242) killed by signal 9 (SIGKILL)"
};
ExitVerdict judge_exit(const ChildExit& e, bool injected, const scenario::Scenario& sc);

// How each agent's last process ended (a restarted agent counts once, by its last incarnation;
// a pack, pack_size(name) > 0, for each of its agents).
AgentEnds agent_ends(const std::vector<ChildExit>& exits, const LaunchPlan& plan);

}  // namespace swarm::launcher
