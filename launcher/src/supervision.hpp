#pragma once
// A run's processes, started and watched: the recorder (in a supervisor of its own), the field
// service once the recorder is ready, the agents in waves, then the mission until the field
// service ends it, an agent aborts it or we are told to stop; then every process is wound down.
#include <chrono>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "environment.hpp"
#include "launch_plan.hpp"
#include "progress.hpp"
#include "swarm/launcher/supervisor.hpp"
#include "swarm/mission/referee.hpp"

namespace swarm::launcher {

class RunSupervision {
 public:
  RunSupervision(const RunOptions& opts, const LaunchPlan& plan, RunEnvironment& env, Progress& progress,
                 const mission::Referee& referee);
  // Starts, supervises and stops every process (the recorder last, once it has drained).
  void run();

  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  const std::vector<ChildExit>& recorder_exits() const { return recorder_exits_; }
  const std::vector<std::string>& failures() const { return failures_; }
  bool interrupted() const { return interrupted_; }
  bool aborted() const { return aborted_; }
  bool none_started() const { return none_started_; }
  // "agent-3" -> its (last) process's pid; a pack's agents: the pack's (0: never started).
  std::map<std::string, pid_t> agent_pids() const;

 private:
  void start(const ChildSpec& c);
  void start_recorder();
  void start_field_service();
  void start_agents();
  void start_wave(const Wave& w);
  void wait_for_wave(const Wave& w);
  void supervise();
  bool poll_exits();  // true: the mission has ended (the field service exited, or an abort)
  void wind_down();
  pid_t start_again(const std::string& name, std::uint32_t incarnation);
  std::size_t agents_alive() const;

  const RunOptions& opts_;
  const LaunchPlan& plan_;
  RunEnvironment& env_;
  Progress& progress_;
  const mission::Referee& referee_;
  // The recorder first, in a supervisor of its own (sup_.wait_all waits for the mission's
  // processes only), and the world once its readers exist (RUN_DIR/recorder.ready).
  Supervisor sup_, recorder_sup_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::map<std::string, std::string> logs_;
  std::map<std::string, pid_t> pids_;
  std::set<std::string> alive_;
  std::vector<ChildExit> exits_, recorder_exits_;
  std::vector<std::string> failures_;
  bool interrupted_ = false, aborted_ = false, field_done_ = false, none_started_ = false;
};

}  // namespace swarm::launcher
