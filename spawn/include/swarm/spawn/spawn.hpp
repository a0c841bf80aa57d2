#pragma once
// Starting programs: fork and exec, with what every child of swarm's needs set up in between. Used
// by the launcher's supervisor (long-running children, their output in files) and by the isolation
// code's commands (`ip`, `nft`, `podman`: run to completion, their output captured).
//
// Every child gets its own process group (a terminal's Ctrl-C reaches only the parent, which stops
// its children in order), the default signal mask and SIGPIPE handler, and stdin from /dev/null
// unless it is fed. Everything the child needs is prepared before fork: the parent may be
// multi-threaded, so between fork and exec the child makes only system calls. A child that cannot
// get to its program (no such file, a namespace it cannot enter) tells the parent through a
// close-on-exec pipe, so `start` and `run` return only once the program runs, and throw a
// SpawnError naming the program and what failed otherwise. No logging here.
#include <sys/types.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::spawn {

enum class Failure {
  EmptyArgv,   // no program given
  Exec,        // argv[0] could not be executed: no such file, not executable (error() says which)
  Netns,       // the network namespace could not be opened or entered
  OutputFile,  // the stdout or stderr file could not be opened
  System,      // pipe or fork failed (out of processes or descriptors)
};

class SpawnError : public std::runtime_error {
 public:
  SpawnError(Failure failure, int error, const std::string& what)
      : std::runtime_error(what), failure_(failure), error_(error) {}
  Failure failure() const { return failure_; }
  int error() const { return error_; }  // the errno of the failed call, 0 for EmptyArgv

 private:
  Failure failure_;
  int error_;
};

struct Spec {
  std::vector<std::string> argv;  // argv[0]: the program's path (not looked up in PATH)
  std::vector<std::string> env;   // "NAME=VALUE" for the child only, over this process's environment
  std::string netns_path;         // non-empty: run in this network namespace (/run/netns/N, /proc/PID/ns/net)
  std::string stdout_path;        // appended to (created 0644); empty: this process's stdout
  std::string stderr_path;        // appended to (created 0644); empty: this process's stderr
  bool die_with_parent = false;   // SIGKILL when this process dies (PR_SET_PDEATHSIG)
};

// Starts the program; returns its pid once it runs. Throws SpawnError.
pid_t start(const Spec& spec);

// How a child ended.
struct Exit {
  int code = 0;    // its exit code, or -1 when a signal killed it
  int signal = 0;  // the signal that killed it, or 0
  static Exit from_status(int wait_status);
  std::string describe() const;  // "exited with code 1" / "killed by signal 9 (SIGKILL)"
};

// Reaps `pid` if it has ended (never blocks); nullopt while it runs.
std::optional<Exit> try_wait(pid_t pid);
// Blocks until `pid` ends and reaps it.
Exit wait(pid_t pid);

struct Captured {
  Exit exit;
  std::string output;  // stdout and stderr together, in the order they were written
};
// Runs the program to its end: `input` is written to its stdin (closed at its end; empty: closed
// at once), stdout and stderr are captured together. spec.stdout_path and stderr_path must be
// empty (std::invalid_argument otherwise). Throws SpawnError as `start` does.
Captured run(const Spec& spec, const std::string& input = {});

// This process's environment with `overrides` ("NAME=VALUE") set, as execve takes it.
std::vector<std::string> environment_with(const std::vector<std::string>& overrides);

}  // namespace swarm::spawn
