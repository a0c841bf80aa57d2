#pragma once
// What the CLI tests share: run the built `swarm` with its stdout and stderr captured apart, and
// a scratch folder per test process.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace swarm::testing {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

inline fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("swarm-cli-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs `swarm ARGS...` (in `cwd` if given), stdout and stderr captured apart.
inline Result run_swarm(const std::vector<std::string>& args, const fs::path& cwd = {}) {
  const fs::path dir = scratch("io");
  const fs::path out = dir / "out", err = dir / "err";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
    std::FILE* o = std::fopen(out.c_str(), "w");
    std::FILE* e = std::fopen(err.c_str(), "w");
    if (!o || !e) ::_exit(126);
    ::dup2(::fileno(o), STDOUT_FILENO);
    ::dup2(::fileno(e), STDERR_FILENO);
    std::vector<std::string> argv = {std::string(SWARM_BIN_DIR) + "/swarm"};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> a;
    for (auto& s : argv) a.push_back(s.data());
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove_all(dir);
  return r;
}

}  // namespace swarm::testing
