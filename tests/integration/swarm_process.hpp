#pragma once
// Helpers for tests that start real swarm processes: run `swarm` as a child, find processes of
// a run folder, and make sure none is left behind.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace swarm::testing {

inline std::string bin(const std::string& name) { return std::string(SWARM_BIN_DIR) + "/" + name; }
inline std::string scenario_path(const std::string& name) {
  return std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

inline std::string fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("swarm-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

// Writes `yaml` to DIR/NAME.yaml (creating DIR) and returns its path: a test's own scenario.
inline std::string write_scenario(const std::string& dir, const std::string& name, const std::string& yaml) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << yaml;
  return path;
}

inline bool alive(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  if (!f) return false;
  std::string pid_s, comm;
  char state = 0;
  f >> pid_s >> comm >> state;
  return state != 'Z' && state != 'X';
}

// A process's command line, arguments separated by spaces.
inline std::string cmdline(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/cmdline");
  std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (auto& c : cmd)
    if (c == '\0') c = ' ';
  return cmd;
}

// Pids of live processes whose command line mentions every one of `needles` (e.g. a run folder).
inline std::vector<pid_t> processes_mentioning(const std::string& needle, const std::string& also = {}) {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = std::stoi(name);
    const std::string cmd = cmdline(pid);
    if (pid != ::getpid() && cmd.find(needle) != std::string::npos && cmd.find(also) != std::string::npos && alive(pid))
      out.push_back(pid);
  }
  return out;
}

// A child process with stdout captured to a file.
struct Child {
  pid_t pid = 0;
  std::string out_path;

  static Child start(const std::vector<std::string>& argv, const std::string& out_path) {
    Child c;
    c.out_path = out_path;
    c.pid = ::fork();
    if (c.pid == 0) {
      std::FILE* f = std::fopen(out_path.c_str(), "w");
      if (f) ::dup2(::fileno(f), STDOUT_FILENO);
      std::vector<char*> a;
      for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
      a.push_back(nullptr);
      ::execv(a[0], a.data());
      ::_exit(127);
    }
    return c;
  }
  // Exit code (128 + signal when killed); -1 on timeout (the child is then killed).
  int wait(std::chrono::seconds timeout = std::chrono::seconds(120)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid, &status, WNOHANG) == pid)
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return -1;
  }
  std::string output() const {
    std::ifstream f(out_path);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  }
};

// True if the file at `path` (a process's log, say) contains `text` (false while it does not exist).
inline bool file_has(const std::string& path, const std::string& text) {
  std::ifstream f(path);
  const std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return all.find(text) != std::string::npos;
}

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

// "" if agent `agent`'s trajectory in RUN_DIR/agent-N.report.json (a process's, over DDS) is
// `expected` (an in-process run's: positions with .x() and .y()) exactly, step by step; else
// where and how it differs.
template <class Trajectory>
std::string trajectory_difference(const std::string& run_dir, std::size_t agent, const Trajectory& expected) {
  const nlohmann::json rep = read_json(run_dir + "/agent-" + std::to_string(agent) + ".report.json");
  const auto& traj = rep["trajectory"];
  std::ostringstream out;
  for (std::size_t k = 0; k < std::min(traj.size(), expected.size()); ++k)
    if (traj[k][0].get<double>() != expected[k].x() || traj[k][1].get<double>() != expected[k].y()) {
      out.precision(17);
      out << "agent " << agent << " leaves the in-process trajectory at step " << k << ": (" << traj[k][0].get<double>()
          << ", " << traj[k][1].get<double>() << ") instead of (" << expected[k].x() << ", " << expected[k].y() << ")";
      return out.str();
    }
  if (traj.size() != expected.size())
    out << "agent " << agent << ": " << traj.size() << " positions over DDS, " << expected.size() << " in process";
  return out.str();
}

}  // namespace swarm::testing
