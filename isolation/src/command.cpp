#include "swarm/isolation/command.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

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

CommandResult run_command(const std::string& tool, const std::vector<std::string>& args, const std::string& input,
                          const std::string& netns_path, const std::vector<std::string>& env) {
  CommandResult r;
  const std::string exe = find_tool(tool);
  if (exe.empty()) {
    r.code = 127;
    r.output = tool + " is not installed (Debian: iproute2 for ip, nftables for nft, podman; deploy/install-deps.sh)";
    return r;
  }
  // Everything the child needs is prepared before fork: the launcher is multi-threaded, so the
  // child may only make system calls until it execs.
  std::vector<std::string> argv_s{exe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = env.empty() ? std::vector<std::string>{} : environment_with(env);
  std::vector<char*> envp;
  for (auto& kv : env_s) envp.push_back(kv.data());
  envp.push_back(nullptr);
  int ns_fd = -1;
  if (!netns_path.empty()) {
    ns_fd = ::open(netns_path.c_str(), O_RDONLY | O_CLOEXEC);
    if (ns_fd < 0) {
      r.code = 127;
      r.output = "cannot open network namespace " + netns_path + ": " + std::strerror(errno);
      return r;
    }
  }
  int out_pipe[2], in_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(in_pipe, O_CLOEXEC) != 0) {
    if (ns_fd >= 0) ::close(ns_fd);
    r.output = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {out_pipe[0], out_pipe[1], in_pipe[0], in_pipe[1], ns_fd})
      if (fd >= 0) ::close(fd);
    r.output = std::string("fork: ") + std::strerror(errno);
    return r;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    ::dup2(in_pipe[0], STDIN_FILENO);
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::dup2(out_pipe[1], STDERR_FILENO);
    if (ns_fd >= 0 && ::setns(ns_fd, CLONE_NEWNET) != 0) {
      static const char msg[] = "setns failed\n";
      (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
      ::_exit(127);
    }
    if (env.empty())
      ::execv(argv[0], argv.data());
    else
      ::execve(argv[0], argv.data(), envp.data());
    static const char msg[] = "exec failed\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(in_pipe[0]);
  if (ns_fd >= 0) ::close(ns_fd);
  // Feed stdin and read the output together (a big batch could otherwise fill both pipes).
  std::size_t written = 0;
  int in_fd = in_pipe[1];
  if (input.empty()) {
    ::close(in_fd);
    in_fd = -1;
  } else
    ::fcntl(in_fd, F_SETFL, O_NONBLOCK);
  char buf[4096];
  for (;;) {
    pollfd fds[2];
    int n = 0;
    fds[n++] = {out_pipe[0], POLLIN, 0};
    if (in_fd >= 0) fds[n++] = {in_fd, POLLOUT, 0};
    if (::poll(fds, n, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (in_fd >= 0 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t w = ::write(in_fd, input.data() + written, input.size() - written);
      if (w > 0) written += static_cast<std::size_t>(w);
      if (w < 0 && errno != EAGAIN && errno != EINTR) written = input.size();
      if (written >= input.size()) {
        ::close(in_fd);
        in_fd = -1;
      }
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t k = ::read(out_pipe[0], buf, sizeof buf);
      if (k > 0)
        r.output.append(buf, static_cast<std::size_t>(k));
      else if (k == 0 || (errno != EINTR && errno != EAGAIN))
        break;
    }
  }
  if (in_fd >= 0) ::close(in_fd);
  ::close(out_pipe[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

}  // namespace swarm::isolation
