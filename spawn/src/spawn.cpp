#include "swarm/spawn/spawn.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace swarm::spawn {

namespace {

// A descriptor of the parent's, closed when it goes out of scope.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  int get() const { return fd_; }
  void reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

// What a child that did not get to its program writes to the report pipe before it exits.
struct Report {
  int stage;  // kEnterNetns or kExec
  int error;  // errno
};
constexpr int kEnterNetns = 1;
constexpr int kExec = 2;

[[noreturn]] void report_and_exit(int fd, int stage, int error) {
  const Report r{stage, error};
  (void)!::write(fd, &r, sizeof r);
  ::_exit(127);
}

// A pipe whose ends close on exec (the child's ends are dup2'ed onto 0, 1, 2, which stay open).
void make_pipe(Fd& read_end, Fd& write_end) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    const int e = errno;
    throw SpawnError(Failure::System, e, std::string("cannot make a pipe: ") + std::strerror(e));
  }
  read_end.reset(fds[0]);
  write_end.reset(fds[1]);
}

// Forks and execs spec.argv with the child's stdin, stdout and stderr on these descriptors of the
// parent's (-1: the parent's own). Returns once the program runs.
pid_t fork_exec(const Spec& spec, int in_fd, int out_fd, int err_fd) {
  if (spec.argv.empty()) throw SpawnError(Failure::EmptyArgv, 0, "no program to start (empty argv)");
  const std::string& program = spec.argv.front();
  std::vector<std::string> argv_s = spec.argv;
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  std::vector<char*> envp;
  if (!spec.env.empty()) {
    env_s = environment_with(spec.env);
    for (auto& kv : env_s) envp.push_back(kv.data());
    envp.push_back(nullptr);
  }
  Fd ns(spec.netns_path.empty() ? -1 : ::open(spec.netns_path.c_str(), O_RDONLY | O_CLOEXEC));
  if (!spec.netns_path.empty() && ns.get() < 0) {
    const int e = errno;
    throw SpawnError(Failure::Netns, e,
                     "cannot open network namespace " + spec.netns_path + " for " + program + ": " + std::strerror(e));
  }
  Fd report_read, report_write;
  make_pipe(report_read, report_write);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    throw SpawnError(Failure::System, e, "cannot fork for " + program + ": " + std::strerror(e));
  }
  if (pid == 0) {
    // The child: system calls only, until exec.
    const int report = report_write.get();
    ::setpgid(0, 0);
    if (spec.die_with_parent) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    }
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    if (in_fd >= 0) ::dup2(in_fd, STDIN_FILENO);
    if (out_fd >= 0) ::dup2(out_fd, STDOUT_FILENO);
    if (err_fd >= 0) ::dup2(err_fd, STDERR_FILENO);
    if (ns.get() >= 0 && ::setns(ns.get(), CLONE_NEWNET) != 0) report_and_exit(report, kEnterNetns, errno);
    if (envp.empty())
      ::execv(argv[0], argv.data());
    else
      ::execve(argv[0], argv.data(), envp.data());
    report_and_exit(report, kExec, errno);
  }
  ns.reset();
  report_write.reset();
  // EOF: the program runs (exec closed the child's end); a Report: it never got there.
  Report r{};
  ssize_t n = 0;
  do n = ::read(report_read.get(), &r, sizeof r);
  while (n < 0 && errno == EINTR);
  if (n != static_cast<ssize_t>(sizeof r)) return pid;
  (void)wait(pid);
  if (r.stage == kEnterNetns)
    throw SpawnError(
        Failure::Netns, r.error,
        "cannot enter network namespace " + spec.netns_path + " for " + program + ": " + std::strerror(r.error));
  throw SpawnError(Failure::Exec, r.error, "cannot start " + program + ": " + std::strerror(r.error));
}

// `path` opened for appending, for the output of `program`.
int open_output(const std::string& path, const std::string& program) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    throw SpawnError(Failure::OutputFile, e,
                     "cannot open " + path + " for the output of " + program + ": " + std::strerror(e));
  }
  return fd;
}

}  // namespace

std::vector<std::string> environment_with(const std::vector<std::string>& overrides) {
  std::vector<std::string> out;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    const std::string key = kv.substr(0, kv.find('='));
    bool overridden = false;
    for (const auto& o : overrides) overridden = overridden || o.substr(0, o.find('=')) == key;
    if (!overridden) out.push_back(kv);
  }
  out.insert(out.end(), overrides.begin(), overrides.end());
  return out;
}

Exit Exit::from_status(int wait_status) {
  Exit e;
  if (WIFSIGNALED(wait_status)) {
    e.code = -1;
    e.signal = WTERMSIG(wait_status);
  } else {
    e.code = WEXITSTATUS(wait_status);
  }
  return e;
}

std::string Exit::describe() const {
  if (signal != 0) {
    const char* abbrev = sigabbrev_np(signal);
    return "killed by signal " + std::to_string(signal) + (abbrev ? std::string(" (SIG") + abbrev + ")" : "");
  }
  return "exited with code " + std::to_string(code);
}

std::optional<Exit> try_wait(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, WNOHANG) != pid) return std::nullopt;
  return Exit::from_status(status);
}

Exit wait(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return Exit{-1, 0};
  return Exit::from_status(status);
}

pid_t start(const Spec& spec) {
  const std::string program = spec.argv.empty() ? std::string() : spec.argv.front();
  Fd in(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  Fd out(spec.stdout_path.empty() ? -1 : open_output(spec.stdout_path, program));
  Fd err(spec.stderr_path.empty() ? -1 : open_output(spec.stderr_path, program));
  return fork_exec(spec, in.get(), out.get(), err.get());
}

Captured run(const Spec& spec, const std::string& input) {
  if (!spec.stdout_path.empty() || !spec.stderr_path.empty())
    throw std::invalid_argument("spawn::run captures the output: a Spec with stdout_path or stderr_path");
  Fd out_read, out_write, in_read, in_write;
  make_pipe(out_read, out_write);
  make_pipe(in_read, in_write);
  const pid_t pid = fork_exec(spec, in_read.get(), out_write.get(), out_write.get());
  out_write.reset();
  in_read.reset();
  // Feed stdin and read the output together (a big input could otherwise fill both pipes).
  Captured c;
  std::size_t written = 0;
  if (input.empty())
    in_write.reset();
  else
    ::fcntl(in_write.get(), F_SETFL, O_NONBLOCK);
  char buf[4096];
  for (;;) {
    pollfd fds[2];
    int n = 0;
    fds[n++] = {out_read.get(), POLLIN, 0};
    if (in_write.get() >= 0) fds[n++] = {in_write.get(), POLLOUT, 0};
    if (::poll(fds, n, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (n > 1 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t w = ::write(in_write.get(), input.data() + written, input.size() - written);
      if (w > 0) written += static_cast<std::size_t>(w);
      if (w < 0 && errno != EAGAIN && errno != EINTR) written = input.size();  // it closed its stdin
      if (written >= input.size()) in_write.reset();
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t k = ::read(out_read.get(), buf, sizeof buf);
      if (k > 0)
        c.output.append(buf, static_cast<std::size_t>(k));
      else if (k == 0 || (errno != EINTR && errno != EAGAIN))
        break;
    }
  }
  in_write.reset();
  out_read.reset();
  c.exit = wait(pid);
  return c;
}

}  // namespace swarm::spawn
