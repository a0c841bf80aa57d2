#pragma once
// The launcher's fault injector (docs/FAULTS.md): fires the scenario's `faults:` and the live
// commands of `swarm fault RUN ...` at their step or time, on the run's processes (signals) and
// in their transport (RUN_DIR/faults/<process>.json, watched by each process), and publishes
// every injected fault as a swarm/event (kind fault_injected / fault_ended / fault_not_injected).
#include <sys/types.h>

#include <spdlog/spdlog.h>

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "observer.hpp"
#include "swarm/faults/schedule.hpp"
#include "swarm/faults/transport.hpp"
#include "swarm/launcher/supervisor.hpp"

namespace swarm::launcher {
// Pack mode keeps one set of transport fault rules and one clock per process, not per agent: a
// drop, delay or partition in the transport layer, or a skew, would hit a pack's neighbours too,
// and is refused with the reason ("" when `f` is fine, or the run is not packed).
std::string pack_mode_refusal(const faults::Fault& f, bool packed);

class FaultInjector {
 public:
  using StartAgain = std::function<pid_t(const std::string& process, std::uint32_t incarnation)>;
  struct Hooks {
    std::function<std::optional<pid_t>(const std::string& process)> pid_of;  // running pid, if any
    // Start `process` again (a new incarnation for an agent); returns its pid.
    StartAgain start_again;
    // Network-layer partitions (`layer: network`, set with --isolation netns): cut every packet
    // between the processes of `a` and those of `b`; heal every cut and return the packets the
    // rules dropped. Unset: such a fault is not injected.
    std::function<void(const std::vector<std::string>& a, const std::vector<std::string>& b)> partition_network;
    std::function<std::uint64_t()> heal_network;
    // Network-layer drops: drop `fraction` of `process`'s outgoing packets (returns a handle);
    // remove that rule and return the packets dropped in that namespace.
    std::function<int(const std::string& process, double fraction)> drop_network;
    std::function<std::uint64_t(const std::string& process, int handle)> remove_drop_network;
    // Pack mode (swarm run --agents-per-process K): the process that runs agent `process`
    // ("pack-16" for "agent-17"), nullopt when it runs in a process of its own. A kill, pause or
    // resume of a packed agent is sent to its pack (RUN_DIR/control/halt/agent-N,
    // runtime::halt_file), not as a signal, so that its neighbours go on; kill-process SIGKILLs
    // the pack. Unset: no packs.
    std::function<std::optional<std::string>(const std::string& process)> pack_of;
    // Process faults on something other than a child process (--isolation container: podman kill,
    // pause, unpause of the process's container). Returns "" or why it failed. Unset: kill(pid, sig).
    std::function<std::string(const std::string& process, int sig)> signal_process;
    // The name the fault's target runs under, for the event's detail (its container). Unset: none.
    std::function<std::string(const std::string& process)> container_of;
  };
  // `planned` are the scenario's faults (validated against `agents`).
  FaultInjector(std::vector<faults::Fault> planned, int agents, std::uint64_t seed, std::string run_dir,
                dds::Participant& participant, std::shared_ptr<spdlog::logger> log, Hooks hooks);
  ~FaultInjector();
  void set_start_again(StartAgain f) { hooks_.start_again = std::move(f); }
  void set_container_hooks(decltype(Hooks::signal_process) signal, decltype(Hooks::container_of) container_of) {
    hooks_.signal_process = std::move(signal);
    hooks_.container_of = std::move(container_of);
  }
  void set_network_hooks(decltype(Hooks::partition_network) cut, decltype(Hooks::heal_network) heal,
                         decltype(Hooks::drop_network) drop, decltype(Hooks::remove_drop_network) undrop) {
    hooks_.partition_network = std::move(cut);
    hooks_.heal_network = std::move(heal);
    hooks_.drop_network = std::move(drop);
    hooks_.remove_drop_network = std::move(undrop);
  }

  // RUN_DIR/faults/<process>.json: the --faults file of a process.
  std::string fault_file(const std::string& process) const;
  // Fires what is due and takes the live commands (RUN_DIR/control/); call every loop iteration.
  // live_commands false: planned faults only; live commands (`swarm fault`) wait in their folder.
  void poll(const Observer& obs, bool live_commands = true);
  // An exit this injector caused (kill, restart): not a failure of the run.
  bool caused(const ChildExit& e) const;
  // Continues every process it paused, answers pending commands and reports the launcher's
  // swarm/event count (swarm/report, for the recorder's loss check); call before stopping the run.
  void finish();
  // A `sample_rejected` event of the launcher's own readers (runtime::report_rejections).
  void report_rejection(nlohmann::json detail, msg::Step step) { event("sample_rejected", step, std::move(detail)); }
  // The launcher's final `samples_rejected` count (runtime::rejection_summary).
  void report_rejection_counts(nlohmann::json summary, msg::Step step) {
    event("samples_rejected", step, std::move(summary));
  }
  // The faults fired: [{index, kind, target, process, step, time_s, origin}].
  const nlohmann::json& fired() const { return fired_; }

 private:
  struct Resolved {
    std::string process;  // "agent-3", "field_service", "recorder"
    std::string why;      // "" or why it could not be resolved
  };
  Resolved resolve(const std::string& target, const Observer& obs) const;
  void fire(const faults::Firing& f, const Observer& obs, double t_s);
  void take_commands(const Observer& obs);
  void reply(const std::string& reply_path, const nlohmann::json& j);
  void write_file(const std::string& process);
  // Pack mode: tells `agent`'s pack to kill, pause or run it (agent_pack.hpp).
  void halt(const std::string& agent, const char* what);
  std::optional<std::string> pack_of(const std::string& process) const {
    return hooks_.pack_of ? hooks_.pack_of(process) : std::nullopt;
  }
  void event(const std::string& kind, msg::Step step, nlohmann::json detail);
  std::vector<std::string> processes() const;
  // Sends `sig` to `process` (its pid, or its container through the hook); "" or why it failed.
  std::string send(const std::string& process, pid_t pid, int sig);

  int agents_;
  std::uint64_t seed_;
  std::string run_dir_;
  std::shared_ptr<spdlog::logger> log_;
  Hooks hooks_;
  std::set<std::size_t> network_cut_;         // network-layer partitions in force (schedule index)
  std::map<std::size_t, int> network_drops_;  // network-layer drops in force: schedule index -> nft handle
  dds::Writer<msg::Event> events_;
  dds::Writer<msg::PublisherReport> report_;
  std::uint64_t event_seq_ = 0;
  faults::Schedule schedule_;
  std::set<std::size_t> preinstalled_;                  // transport faults already in the files
  std::map<std::string, faults::ProcessFaults> files_;  // by process
  std::map<std::size_t, std::string> resolved_;         // fault index -> process it hit
  std::map<std::size_t, std::string> live_replies_;     // fault index -> reply file of its command
  std::set<std::size_t> live_;                          // faults that came from swarm fault
  std::map<std::size_t, double> waiting_since_;         // faults whose target does not resolve yet
  std::set<std::pair<std::string, pid_t>> killed_;      // exits we caused
  std::set<std::string> paused_;
  std::map<std::string, std::uint32_t> incarnation_;
  double created_wall_ = 0;                   // the schedule's time 0 (launcher time)
  std::map<std::size_t, double> held_;        // planned time_s faults until step 1 is seen
  std::optional<double> mission_start_wall_;  // wall time the world's step 1 was seen
  nlohmann::json fired_ = nlohmann::json::array();
};

}  // namespace swarm::launcher
