#include "swarm/runtime/process.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "swarm/dds/config.hpp"
#include "swarm/dds/entity.hpp"
#include "swarm/runtime/faults.hpp"

namespace swarm::runtime {
namespace fs = std::filesystem;

void add_process_flags(CLI::App& app, ProcessFlags& flags) {
  app.add_option("--dds-config", flags.dds_config,
                 "Cyclone DDS XML config (default: $CYCLONEDDS_URI, else the shipped loopback-only "
                 "deploy/cyclonedds.xml)");
  app.add_option("--domain", flags.domain, "DDS domain id (default: $SWARM_DDS_DOMAIN, else 0)")
      ->check(CLI::Range(0, kMaxDomain));
  app.add_option("--log-level", flags.log_level, "trace, debug, info, warn, error or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--run-dir", flags.run_dir, "folder for this process's log and end-of-run report")
      ->capture_default_str();
  app.add_option("--faults", flags.faults_file,
                 "fault rules of this process (JSON, watched; written by `swarm run`, docs/FAULTS.md)");
  app.add_option("--security", flags.security,
                 "plain, or secure: DDS Security with the credentials in the DDS config, each writer in its "
                 "process's partition (docs/SECURITY.md)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, dds::Security>{{"plain", dds::Security::plain}, {"secure", dds::Security::secure}}));
  app.add_option("--dds-naming", flags.naming,
                 "swarm (topics swarm/pose, types swarm::msg::Pose), or ros2: ROS 2's names (rt/swarm/pose, "
                 "swarm_msgs::msg::dds_::Pose_; docs/INTEROP.md, \"ROS 2\")")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, dds::Naming>{{"swarm", dds::Naming::swarm}, {"ros2", dds::Naming::ros2}}));
}

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string share_path(const std::string& relative) {
  if (const char* home = std::getenv("SWARM_HOME"); home && *home) {
    const fs::path p = fs::path(home) / relative;
    if (fs::exists(p)) return p.string();
  }
  const fs::path installed = fs::path(executable_dir()).parent_path() / "share" / "swarm" / relative;
  if (fs::exists(installed)) return installed.string();
  return (fs::path(SWARM_SOURCE_DIR) / relative).string();
}

std::string apply_process_flags(const ProcessFlags& flags) {
  std::error_code ec;
  fs::create_directories(flags.run_dir, ec);
  if (ec) throw std::runtime_error("--run-dir " + flags.run_dir + ": " + ec.message());
  int domain = flags.domain;
  if (domain < 0) {
    const char* env = std::getenv("SWARM_DDS_DOMAIN");
    domain = env && *env ? std::atoi(env) : 0;
    if (domain < 0 || domain > kMaxDomain)
      throw std::runtime_error("SWARM_DDS_DOMAIN must be 0.." + std::to_string(kMaxDomain));
  }
  dds::set_default_domain(static_cast<dds_domainid_t>(domain));
  dds::set_default_security(flags.security);
  dds::set_default_naming(flags.naming);
  if (!flags.faults_file.empty()) watch_fault_file(flags.faults_file);
  return dds::use_config(flags.dds_config, share_path("deploy/cyclonedds.xml"));
}

DomainLease::DomainLease() {
  for (int d = 1; d <= kMaxDomain; ++d) {
    const std::string path = "/tmp/swarm-dds-domain-" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      domain_ = d;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("every DDS domain 1.." + std::to_string(kMaxDomain) +
                           " is in use by another swarm run on this machine");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

void write_report(const std::string& run_dir, const std::string& name, const nlohmann::json& report) {
  const fs::path final_path = fs::path(run_dir) / (name + ".report.json");
  const fs::path tmp = final_path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << report.dump(2) << '\n';
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, final_path);
}

}  // namespace swarm::runtime

namespace swarm::runtime {
std::string halt_file(const std::string& run_dir, const std::string& agent) {
  return (fs::path(run_dir) / "control" / "halt" / agent).string();
}
}  // namespace swarm::runtime

#include "swarm/config/scenario.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::runtime {
int run_process(CLI::App& app, int argc, char** argv,
                const std::function<int(std::shared_ptr<spdlog::logger>& log)>& body) {
  install_stop_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  std::shared_ptr<spdlog::logger> log;
  try {
    const int rc = body(log);
    if (log) log->flush();
    return rc;
  } catch (const scenario::ScenarioError& e) {
    if (log) log->error("{}", e.what());
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    if (log) {
      log->critical("{}", e.what());
      log->flush();
    } else {
      std::fprintf(stderr, "error: %s\n", e.what());
    }
    return kExitFailure;
  }
}
}  // namespace swarm::runtime
