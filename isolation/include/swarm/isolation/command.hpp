#pragma once
// Runs `ip`, `nft` and `podman` (no shell; swarm_spawn's run): argv in, exit code and combined output
// out, optionally inside a network namespace (setns in the child before exec). Each command gets its
// own process group and a default signal mask, so a second Ctrl-C at the terminal cannot cut a
// teardown short.
#include <string>
#include <vector>

namespace swarm::isolation {

struct CommandResult {
  int code = -1;       // exit code; 128 + signal when killed; 127 when it could not start
  std::string output;  // stdout and stderr together
  bool ok() const { return code == 0; }
};

// `tool` is a bare name ("ip", "nft") looked up in /usr/sbin, /sbin, /usr/bin, /bin, then PATH.
// `input` is written to the command's stdin (e.g. for `ip -batch -` or `nft -f -`).
// `netns_path` (e.g. /run/netns/NAME, or /proc/PID/ns/net of a container): run the command inside
// that network namespace. `env`: "NAME=VALUE" set for the command only (e.g. podman's
// CONTAINERS_CONF), on top of this process's environment.
CommandResult run_command(const std::string& tool, const std::vector<std::string>& args, const std::string& input = {},
                          const std::string& netns_path = {}, const std::vector<std::string>& env = {});

// The full path of a tool, or "" when it is not installed.
std::string find_tool(const std::string& tool);

// "ip -n X link ..." for error messages.
std::string describe_command(const std::string& tool, const std::vector<std::string>& args);

}  // namespace swarm::isolation
