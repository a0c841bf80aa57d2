#pragma once
// Starts and watches the processes of a run. Each child gets its own process group (so a
// terminal's Ctrl-C reaches only the launcher, which shuts the run down in order) and dies with
// the launcher (PR_SET_PDEATHSIG), so that no process is ever left behind.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace swarm::launcher {

struct ChildSpec {
  std::string name;               // "field_service", "agent-3", ...
  std::vector<std::string> argv;  // argv[0] = executable path
  std::string stdout_path;        // where the child's stdout goes
  std::string stderr_path;        // empty: inherit the launcher's stderr
  std::string log_path;           // the child's own log (for the last lines on a failure)
  std::string netns_path;         // non-empty: the child runs in this network namespace (/run/netns/NAME)
  std::vector<std::string> env;   // "NAME=VALUE" set for the child only (e.g. its CYCLONEDDS_URI)
};

struct ChildExit {
  std::string name;
  pid_t pid = 0;
  int code = 0;                  // exit code, or -1 if killed by a signal
  int signal = 0;                // the signal, or 0
  bool expected = false;         // the supervisor was stopping it
  std::string describe() const;  // "exited with code 1" / "killed by signal 9 (SIGKILL)"
};

class Supervisor {
 public:
  Supervisor() = default;
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;
  ~Supervisor();  // kills whatever is still running

  // Starts a child; returns once its program runs. Throws spawn::SpawnError (a std::runtime_error
  // that begins with the child's name) if it cannot: no such program, a namespace it cannot enter,
  // an output file it cannot open.
  pid_t start(const ChildSpec& spec);
  // Reaps children that have exited since the last call.
  std::vector<ChildExit> poll();
  // Sends `sig` to every running child.
  void signal_all(int sig);
  // SIGTERM, wait up to `grace`, then SIGKILL; returns the exits reaped meanwhile.
  std::vector<ChildExit> stop_all(std::chrono::milliseconds grace);
  // Waits up to `timeout` for every child to exit on its own; returns the exits.
  std::vector<ChildExit> wait_all(std::chrono::milliseconds timeout);
  std::size_t running() const;
  std::optional<pid_t> pid_of(const std::string& name) const;

  // The last `n` lines of a file (for reporting a failed child).
  static std::string tail(const std::string& path, int n);

 private:
  struct Child {
    ChildSpec spec;
    pid_t pid = 0;
    bool running = true;
    bool stopping = false;
  };
  std::vector<Child> children_;
};

}  // namespace swarm::launcher
