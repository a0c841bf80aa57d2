#include "swarm/launcher/supervisor.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "swarm/isolation/command.hpp"

namespace swarm::launcher {

std::string ChildExit::describe() const {
  if (signal != 0) {
    const char* abbrev = sigabbrev_np(signal);
    return "killed by signal " + std::to_string(signal) + (abbrev ? std::string(" (SIG") + abbrev + ")" : "");
  }
  return "exited with code " + std::to_string(code);
}

Supervisor::~Supervisor() {
  if (running() > 0) stop_all(std::chrono::milliseconds(2000));
}

pid_t Supervisor::start(const ChildSpec& spec) {
  if (spec.argv.empty()) throw std::invalid_argument("Supervisor::start: empty argv for " + spec.name);
  std::vector<char*> argv;
  for (const auto& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The child's environment and namespace are prepared here: between fork and exec the child of
  // a multi-threaded process may only make system calls.
  std::vector<std::string> env_s;
  std::vector<char*> envp;
  if (!spec.env.empty()) {
    env_s = isolation::environment_with(spec.env);
    for (auto& kv : env_s) envp.push_back(kv.data());
    envp.push_back(nullptr);
  }
  int ns_fd = -1;
  if (!spec.netns_path.empty()) {
    ns_fd = ::open(spec.netns_path.c_str(), O_RDONLY | O_CLOEXEC);
    if (ns_fd < 0)
      throw std::runtime_error("cannot open network namespace " + spec.netns_path + " for " + spec.name + ": " +
                               std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    if (ns_fd >= 0) ::close(ns_fd);
    throw std::runtime_error("fork failed for " + spec.name + ": " + std::strerror(errno));
  }
  if (pid == 0) {
    // Child: own process group; die with the launcher; default signal mask and handlers.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the launcher died before prctl took effect
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    if (!spec.stdout_path.empty()) {
      const int fd = ::open(spec.stdout_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        ::dup2(fd, STDOUT_FILENO);
        ::close(fd);
      }
    }
    if (!spec.stderr_path.empty()) {
      const int fd = ::open(spec.stderr_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        ::dup2(fd, STDERR_FILENO);
        ::close(fd);
      }
    }
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) {
      ::dup2(devnull, STDIN_FILENO);
      ::close(devnull);
    }
    if (ns_fd >= 0 && ::setns(ns_fd, CLONE_NEWNET) != 0) {
      static const char msg[] = "cannot enter the child's network namespace (setns)\n";
      (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
      ::_exit(127);
    }
    if (envp.empty())
      ::execv(argv[0], argv.data());
    else
      ::execve(argv[0], argv.data(), envp.data());
    const std::string msg = "cannot start " + spec.argv[0] + ": " + std::strerror(errno) + "\n";
    (void)!::write(STDERR_FILENO, msg.data(), msg.size());
    ::_exit(127);
  }
  if (ns_fd >= 0) ::close(ns_fd);
  ::setpgid(pid, pid);  // also from the parent, so it holds before the child runs
  children_.push_back(Child{spec, pid, true, false});
  return pid;
}

std::vector<ChildExit> Supervisor::poll() {
  std::vector<ChildExit> out;
  for (auto& c : children_) {
    if (!c.running) continue;
    int status = 0;
    const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
    if (r != c.pid) continue;
    c.running = false;
    ChildExit e;
    e.name = c.spec.name;
    e.pid = c.pid;
    e.expected = c.stopping;
    if (WIFSIGNALED(status)) {
      e.code = -1;
      e.signal = WTERMSIG(status);
    } else
      e.code = WEXITSTATUS(status);
    out.push_back(e);
  }
  return out;
}

void Supervisor::signal_all(int sig) {
  for (auto& c : children_)
    if (c.running) ::kill(c.pid, sig);
}

std::vector<ChildExit> Supervisor::wait_all(std::chrono::milliseconds timeout) {
  std::vector<ChildExit> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running() > 0 && std::chrono::steady_clock::now() < deadline) {
    for (auto& e : poll()) out.push_back(e);
    if (running() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return out;
}

std::vector<ChildExit> Supervisor::stop_all(std::chrono::milliseconds grace) {
  for (auto& c : children_)
    if (c.running) {
      c.stopping = true;
      ::kill(c.pid, SIGCONT);
      ::kill(c.pid, SIGTERM);
    }
  auto out = wait_all(grace);
  if (running() > 0) {
    signal_all(SIGKILL);
    for (auto& e : wait_all(std::chrono::milliseconds(5000))) out.push_back(e);
  }
  return out;
}

std::size_t Supervisor::running() const {
  std::size_t n = 0;
  for (const auto& c : children_) n += c.running ? 1 : 0;
  return n;
}

std::optional<pid_t> Supervisor::pid_of(const std::string& name) const {
  for (const auto& c : children_)
    if (c.spec.name == name) return c.pid;
  return std::nullopt;
}

std::string Supervisor::tail(const std::string& path, int n) {
  std::ifstream f(path);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(f, line)) {
    lines.push_back(line);
    if (static_cast<int>(lines.size()) > n) lines.pop_front();
  }
  std::string out;
  for (const auto& l : lines) out += "    " + l + "\n";
  return out;
}

}  // namespace swarm::launcher
