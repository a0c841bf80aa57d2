#pragma once
// What every swarm process (field service, agent, recorder, launcher) shares on its command line
// and at its end.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "swarm/dds/entity.hpp"

namespace swarm::runtime {

// Exit codes of every swarm process (README, "Exit codes").
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,    // runtime error, or the mission did not complete
  kExitUsage = 2,      // bad flag or scenario: nothing was started
  kExitLostWorld = 3,  // an agent lost the field service (lock-step cannot go on)
  kExitInterrupted = 130,
};

struct ProcessFlags {
  std::optional<std::string> dds_config;  // --dds-config FILE (else CYCLONEDDS_URI, else shipped)
  std::string log_level = "info";         // --log-level
  std::string run_dir = ".";              // --run-dir: logs and the end-of-process report go here
  int domain = -1;                        // --domain: DDS domain (-1: $SWARM_DDS_DOMAIN, else 0)
  std::string faults_file;                // --faults FILE: this process's fault rules (runtime/faults.hpp)
  // --security plain|secure: secure mode's partitions (dds::Security); the credentials come with
  // the DDS config (RUN/security/NAME.xml, appended to CYCLONEDDS_URI by `swarm run --secure`).
  dds::Security security = dds::Security::plain;
  // --dds-naming swarm|ros2: the names of topics and types on the wire (dds::Naming), the run's.
  dds::Naming naming = dds::Naming::swarm;
};

// Highest DDS domain id the shipped config leaves room for (ports 7400 + 1000 d + ...).
inline constexpr int kMaxDomain = 57;

// A DDS domain no other `swarm run` on this machine is using, held (by an flock on
// /tmp/swarm-dds-domain-<d>.lock) until the returned object is destroyed.
class DomainLease {
 public:
  DomainLease();  // throws std::runtime_error when every domain 1..kMaxDomain is taken
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  int domain() const { return domain_; }

 private:
  int domain_ = -1;
  int fd_ = -1;
};

// Adds --dds-config, --domain, --log-level, --run-dir, --faults, --security and --dds-naming to `app`.
void add_process_flags(CLI::App& app, ProcessFlags& flags);

// A file shipped with swarm (e.g. "deploy/cyclonedds.xml", "scenarios"): looked up under
// $SWARM_HOME, then ../share/swarm next to the executable, then the source tree it was built from.
std::string share_path(const std::string& relative);

// Directory of the running executable (where swarm-agent and swarm-field-service live).
std::string executable_dir();

// Applies ProcessFlags: creates run_dir, exports the DDS config, sets the DDS domain, watches the
// --faults file. Returns
// the DDS URI in use.
std::string apply_process_flags(const ProcessFlags& flags);

// Writes `report` to run_dir/<name>.report.json atomically (write + rename).
void write_report(const std::string& run_dir, const std::string& name, const nlohmann::json& report);

// Pack mode (swarm-agent --ids): the file through which the launcher halts one agent of a pack
// (`agent`: "agent-N"), RUN_DIR/control/halt/agent-N, holding one word: kill, pause or run.
std::string halt_file(const std::string& run_dir, const std::string& agent);

}  // namespace swarm::runtime

#include <functional>
#include <memory>

#include <spdlog/spdlog.h>

namespace swarm::runtime {
// The common frame of every process's main: installs the stop handlers (before any thread),
// parses argv (--help exits 0, a bad flag exits 2), then runs `body`, catching once: a
// ScenarioError exits 2, any other exception is logged (to `log`, once body has set it up) and
// exits 1. `body` returns the process's exit code.
int run_process(CLI::App& app, int argc, char** argv,
                const std::function<int(std::shared_ptr<spdlog::logger>& log)>& body);
}  // namespace swarm::runtime
