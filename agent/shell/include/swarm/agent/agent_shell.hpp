#pragma once
// AgentShell: one agent over DDS. It owns the agent's DDS endpoints and its group-formation
// service (GroupShell), and is the AgentPort of the agent's pure driver (swarm_driver's
// AgentDriver, the same driver the in-memory simulation runs): samples in, the driver decides,
// what it publishes goes out. Everything that is about time and the wire lives here: taking the
// step's inputs where they arrive (a dds::DataListener, in the thread that delivered them), the
// wait on the group service's readers, discovery before the first pose, the wall-clock timer,
// losing the world, and the process's report. swarm-agent's main only parses flags and runs it.
// (docs/ARCHITECTURE.md, "The critical path".)
#include <array>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "swarm/config/scenario.hpp"
#include "swarm/driver/agent_driver.hpp"
#include "swarm/groups/group_shell.hpp"

namespace swarm::agent {

struct AgentShellOptions {
  msg::AgentId id = 0;
  std::uint32_t incarnation = 0;
  std::string run_dir = ".";
  double world_timeout_s = 10.0;                    // no clock for this long (from the first step): give up
  std::optional<groups::ScriptedRequest> scripted;  // --request-help STEP:NMIN
  std::optional<Vec3> start_at;                     // --start-at (a restarted agent resumes where it was)
  // Pack mode (agent_pack.hpp): the process's one DDS participant, which this agent's endpoints
  // share (through a view with its own identity, "agent-N"), and how many agents the process
  // runs (its report's rss_mb is the process's share per agent). nullptr: a participant of its own.
  dds::Participant* host = nullptr;
  std::size_t pack_size = 1;
};

class AgentShell final : private driver::AgentPort {
 public:
  AgentShell(const scenario::Scenario& sc, const AgentShellOptions& o, std::shared_ptr<spdlog::logger> log);
  ~AgentShell() override;
  AgentShell(const AgentShell&) = delete;
  AgentShell& operator=(const AgentShell&) = delete;

  // Runs until the world stops the run, the world is lost, or a stop is requested; returns the
  // process's exit code (runtime::ExitCode), or kHalted after halt(Halt::Kill).
  int run();

  // Pack mode: a fault on this agent alone (its pack's neighbours go on). Pause: the agent takes
  // nothing and does nothing until Run; Kill: run() returns kHalted at once, without its end
  // (no report, no agent_stopped event: as a killed process), and the caller deletes the shell,
  // whose writers then dispose their instances. Thread-safe.
  enum class Halt { Run, Pause, Kill };
  static constexpr int kHalted = -9;
  void halt(Halt h) { halt_.store(static_cast<int>(h)); }
  // Wakes run() (a stop, a halt). Thread-safe.
  void interrupt();

 private:
  // driver::AgentPort
  void publish_pose(const msg::Pose& p) override;
  void publish_measurement(const msg::Measurement& m) override;
  void publish_estimate(const msg::GroupEstimate& e) override;
  void publish_switch(const msg::SwitchRequest& s) override;
  void publish_event(const msg::Event& e) override;
  void request_help(const agent::HelpRequest& h) override;
  void dissolve(const std::string& reason) override;
  void request_merge(const agent::MergeRequest& m) override;
  const agent::Membership& membership() override;
  msg::GroupId group_id() override;

  struct Endpoints;
  // The world's samples (readings, clock) raise a DataListener callback in the thread that
  // delivered them; it takes every input (the peers' too) and in lock-step the driver acts there.
  // The peers' readers stay on run()'s wait set (agent_endpoints.hpp says why). The callback runs
  // under the listener's lock, which run() holds while it touches the shell's and the driver's
  // state: a callback never blocks on it inside Cyclone (one that finds it held is run by run()'s
  // thread as it lets go; dds/include/swarm/dds/listener.hpp).
  void on_inputs();  // the listener's callback
  void take_inputs();
  bool wait_for_peers();
  bool wait_for_recorder();
  bool wait_for_readers_in_step();
  bool start_observed();
  // The start-up gates' one wait loop (agent_startup.cpp): polls `done` every 10 ms or sooner,
  // taking the inputs and ticking the group service meanwhile, until it holds (done), a stop or a
  // kill (interrupted), or the deadline or `give_up` (gave_up).
  enum class GateWait { done, gave_up, interrupted };
  GateWait wait_gate(std::chrono::steady_clock::time_point deadline, const std::function<bool()>& done,
                     const std::function<bool()>& give_up = {});
  bool world_lost() const;
  double world_allowance_s() const;
  double now_s() const;
  void log_notices();
  void event(const std::string& kind, const std::string& detail, std::int32_t severity = 0);
  void finish();
  bool halted();  // waits while paused; true once killed

  const scenario::Scenario& sc_;
  AgentShellOptions o_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<Endpoints> dds_;
  std::optional<driver::AgentDriver> driver_;
  agent::Membership membership_;
  std::uint64_t refused_ = 0;
  std::string refusal_;
  bool requested_ = false;
  std::uint64_t event_seq_ = 0, late_steps_ = 0;
  bool ready_reported_ = false;
  double ready_s_ = 0.0;
  double observers_wait_s_ = 0.0;  // start_observed
  std::string reason_ = "stopped";
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_world_heard_ = started_;
  std::optional<std::chrono::steady_clock::time_point> world_gone_since_;
  std::vector<std::array<double, 3>> trajectory_;
  std::atomic<int> halt_{static_cast<int>(Halt::Run)};
  std::exception_ptr failure_;  // thrown in a callback, rethrown by run()
};

}  // namespace swarm::agent
