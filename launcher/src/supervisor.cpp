#include "swarm/launcher/supervisor.hpp"

#include <signal.h>

#include <deque>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "swarm/spawn/spawn.hpp"

namespace swarm::launcher {

std::string ChildExit::describe() const { return spawn::Exit{code, signal}.describe(); }

Supervisor::~Supervisor() {
  if (running() > 0) stop_all(std::chrono::milliseconds(2000));
}

pid_t Supervisor::start(const ChildSpec& spec) {
  if (spec.argv.empty()) throw std::invalid_argument("Supervisor::start: empty argv for " + spec.name);
  spawn::Spec s;
  s.argv = spec.argv;
  s.env = spec.env;
  s.netns_path = spec.netns_path;
  s.stdout_path = spec.stdout_path;
  s.stderr_path = spec.stderr_path;
  s.die_with_parent = true;
  pid_t pid = 0;
  try {
    pid = spawn::start(s);
  } catch (const spawn::SpawnError& e) {
    throw spawn::SpawnError(e.failure(), e.error(), spec.name + ": " + e.what());
  }
  children_.push_back(Child{spec, pid, true, false});
  return pid;
}

std::vector<ChildExit> Supervisor::poll() {
  std::vector<ChildExit> out;
  for (auto& c : children_) {
    if (!c.running) continue;
    const std::optional<spawn::Exit> x = spawn::try_wait(c.pid);
    if (!x) continue;
    c.running = false;
    out.push_back(ChildExit{c.spec.name, c.pid, x->code, x->signal, c.stopping});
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
