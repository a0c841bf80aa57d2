#include "swarm/dds/config.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace swarm::dds {
namespace fs = std::filesystem;

std::string use_config(const std::optional<std::string>& explicit_path, const std::string& default_path) {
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
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  return uri;
}

int lease_for_processes(int processes) {
  if (processes <= kLargeRunProcesses) return 5;
  return std::min(30, std::max(5, processes / 6));
}

std::string large_run_fragment(int processes) {
  if (processes <= kLargeRunProcesses) return "";
  return "<Discovery><LeaseDuration>" + std::to_string(lease_for_processes(processes)) +
         "s</LeaseDuration></Discovery><Internal><HeartbeatInterval>4s</HeartbeatInterval>"
         "<MultipleReceiveThreads>false</MultipleReceiveThreads></Internal>";
}

std::string sizing_fragment(int processes) {
  if (processes < 1) throw std::invalid_argument("sizing_fragment: processes must be positive");
  return "<Discovery><MaxAutoParticipantIndex>" + std::to_string(std::min(250, processes + 8)) +
         "</MaxAutoParticipantIndex></Discovery>" + large_run_fragment(processes);
}

}  // namespace swarm::dds
