#include "swarm/isolation/command.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "swarm/spawn/spawn.hpp"

namespace swarm::isolation {
namespace fs = std::filesystem;

std::string find_tool(const std::string& tool) {
  for (const char* dir : {"/usr/sbin", "/sbin", "/usr/bin", "/bin"}) {
    const fs::path p = fs::path(dir) / tool;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  if (const char* path = std::getenv("PATH")) {
    std::stringstream s(path);
    std::string dir;
    while (std::getline(s, dir, ':')) {
      if (dir.empty()) continue;
      const fs::path p = fs::path(dir) / tool;
      if (::access(p.c_str(), X_OK) == 0) return p.string();
    }
  }
  return {};
}

std::string describe_command(const std::string& tool, const std::vector<std::string>& args) {
  std::string s = tool;
  for (const auto& a : args) s += " " + a;
  return s;
}

CommandResult run_command(const std::string& tool, const std::vector<std::string>& args, const std::string& input,
                          const std::string& netns_path, const std::vector<std::string>& env) {
  CommandResult r;
  const std::string exe = find_tool(tool);
  if (exe.empty()) {
    r.code = 127;
    r.output = tool + " is not installed (Debian: iproute2 for ip, nftables for nft, podman; deploy/install-deps.sh)";
    return r;
  }
  spawn::Spec s;
  s.argv = {exe};
  s.argv.insert(s.argv.end(), args.begin(), args.end());
  s.env = env;
  s.netns_path = netns_path;
  try {
    const spawn::Captured c = spawn::run(s, input);
    r.code = c.exit.signal != 0 ? 128 + c.exit.signal : c.exit.code;
    r.output = c.output;
  } catch (const spawn::SpawnError& e) {
    r.code = 127;
    r.output = e.what();
  }
  return r;
}

}  // namespace swarm::isolation
