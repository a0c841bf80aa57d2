#include "swarm/dds/config.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace swarm::dds {
namespace fs = std::filesystem;

std::string resolve_config(const std::optional<std::string>& explicit_path, const std::string& default_path) {
  std::string uri;
  if (explicit_path && !explicit_path->empty()) {
    const std::string& p = *explicit_path;
    if (p.rfind("file://", 0) == 0 || p.find('<') != std::string::npos) {
      uri = p;  // a URI or inline XML, as CYCLONEDDS_URI accepts
    } else {
      if (!fs::exists(p)) throw std::runtime_error("--dds-config: no such file: " + p);
      uri = "file://" + fs::absolute(p).string();
    }
  } else if (const char* env = std::getenv("CYCLONEDDS_URI"); env && *env) {
    uri = env;
  } else {
    const std::string& p = default_path;
    if (!fs::exists(p))
      throw std::runtime_error("the shipped DDS config is missing (" + p +
                               "); pass --dds-config FILE or set CYCLONEDDS_URI");
    uri = "file://" + p;
  }
  return uri;
}

std::string use_config(const std::optional<std::string>& explicit_path, const std::string& default_path) {
  std::string uri = resolve_config(explicit_path, default_path);
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  return uri;
}

int lease_for_processes(int processes) {
  if (processes <= kLargeRunProcesses) return 5;
  return std::min(30, std::max(5, processes / 6));
}

int heartbeat_ms_for_processes(int processes) {
  if (processes > kLargeRunProcesses) return 4000;
  if (processes <= 20) return 100;
  // 100 ms x (processes / 20)^2: the discovery heartbeats of one interval are about 2 N^2
  // datagrams, so this keeps their rate where it is at 20 processes.
  return 100 * processes * processes / 400;
}

std::string timing_fragment(int processes) {
  if (processes < 1) throw std::invalid_argument("timing_fragment: processes must be positive");
  const std::string heartbeat =
      "<HeartbeatInterval>" + std::to_string(heartbeat_ms_for_processes(processes)) + "ms</HeartbeatInterval>";
  if (processes <= kLargeRunProcesses) return "<Internal>" + heartbeat + "</Internal>";
  return "<Discovery><LeaseDuration>" + std::to_string(lease_for_processes(processes)) +
         "s</LeaseDuration></Discovery><Internal>" + heartbeat +
         "<MultipleReceiveThreads>false</MultipleReceiveThreads></Internal>";
}

std::string sizing_fragment(int processes) {
  if (processes < 1) throw std::invalid_argument("sizing_fragment: processes must be positive");
  return "<Discovery><MaxAutoParticipantIndex>" + std::to_string(std::min(250, processes + 8)) +
         "</MaxAutoParticipantIndex></Discovery>" + timing_fragment(processes);
}

}  // namespace swarm::dds
