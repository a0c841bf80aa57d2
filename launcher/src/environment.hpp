#pragma once
// A run's environment, set up before its first process starts and torn down after its last has
// ended: the run folder, the DDS domain and configs, secure mode's credentials, the launcher's
// log, the network namespaces or containers (--isolation), the launcher's DDS observer and the
// fault injector. Its destructor tears down whatever teardown() did not (a run that throws).
#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "injector.hpp"
#include "launch_plan.hpp"
#include "observer.hpp"
#include "progress.hpp"
#include "swarm/field/world.hpp"
#include "swarm/isolation/container.hpp"
#include "swarm/isolation/netns.hpp"
#include "swarm/launcher/supervisor.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/security/credentials.hpp"

namespace swarm::launcher {

class RunEnvironment {
 public:
  // Throws scenario::ScenarioError when the run folder is refused (it holds a run, is not
  // writable, or has no room) and std::runtime_error when a part cannot be set up.
  RunEnvironment(const RunOptions& opts, const LaunchPlan& plan, const field::World& world, Progress& progress);
  ~RunEnvironment();
  RunEnvironment(const RunEnvironment&) = delete;
  RunEnvironment& operator=(const RunEnvironment&) = delete;

  const std::string& run_dir() const { return run_dir_; }
  int domain() const { return domain_; }
  const std::shared_ptr<spdlog::logger>& log() const { return log_; }
  Observer& observer() { return *observer_; }
  FaultInjector& injector() { return *injector_; }
  isolation::ContainerRun* containers() { return containers_.get(); }
  // The running pid of each process by name, for the injector (a pack's agents: the pack's).
  std::map<std::string, pid_t>& fault_pids() { return fault_pids_; }
  // Pack mode: the pack process of each agent ("agent-17" -> "pack-16"), until it is restarted in
  // a process of its own.
  std::map<std::string, std::string>& pack_of() { return pack_of_; }

  // The process `p` as the supervisor starts it: its argv (in a container: a foreground `podman
  // run`), its files in the run folder and its DDS config.
  ChildSpec child(const ProcessSpec& p, std::uint32_t incarnation = 0) const;
  // The summary's "security": {"mode": "plain"}, or secure mode's credentials.
  nlohmann::json security_summary() const;
  // Ends the injector and the observer, then removes the namespaces or containers (every process
  // has ended): what could not be removed goes into summary.process_failures, the figures into
  // summary.isolation.
  void teardown(nlohmann::json& summary);

 private:
  void make_run_folder();
  void configure_dds();
  void isolate(Progress& progress);
  void start_containers(Progress& progress);
  void observe();
  void inject();
  // A member's generated config (one participant index per namespace), and the run's heartbeat
  // (and a large run's lease).
  std::string member_uri(const std::string& member) const;
  // A process's DDS config in secure mode: the run's, then its own <Security> (RUN_DIR/security/NAME.xml).
  std::string secured(std::string uri, const std::string& process) const;

  const RunOptions& opts_;
  const LaunchPlan& plan_;
  const field::World& world_;  // (the ROS 2 mirror's noise model)
  std::string run_dir_, scenario_copy_, bin_;
  // Every run gets a DDS domain of its own, so concurrent runs on one machine stay apart (unless
  // the user names one with --domain).
  std::optional<runtime::DomainLease> lease_;
  int domain_ = 0;
  std::string dds_uri_;
  std::vector<std::string> common_;
  std::optional<security::RunCredentials> credentials_;
  double credentials_s_ = 0.0;
  std::shared_ptr<spdlog::logger> log_;
  // --isolation netns: one network namespace per process (isolation/netns.hpp). The launcher
  // stays in the host's namespace; only its DDS observer joins one of its own ("observer").
  // --isolation container: one podman container per process (isolation/container.hpp), the
  // observer in a container of its own that only holds its namespace.
  std::optional<isolation::RunNetwork> netns_;
  std::unique_ptr<isolation::ContainerRun> containers_;
  std::vector<std::pair<std::string, std::string>> member_configs_;  // member -> its Cyclone config
  std::string timing_;
  // The observer (and the injector's writers on its participant) must go before the namespaces:
  // Cyclone wakes its receive threads through the participant's own interface, and a participant
  // whose namespace has lost its veth never finishes dds_delete (a hang at the end and on Ctrl-C).
  std::optional<Observer> observer_;
  std::map<std::string, pid_t> fault_pids_;
  std::map<std::string, std::string> pack_of_;
  std::optional<FaultInjector> injector_;
  bool torn_down_ = false;
};

}  // namespace swarm::launcher
