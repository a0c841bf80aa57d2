// The Supervisor: starts children, tells how they ended, and never leaves one behind.
#include <gtest/gtest.h>
#include <signal.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "swarm/launcher/supervisor.hpp"

using namespace swarm::launcher;
using namespace std::chrono_literals;

namespace {
ChildSpec sh(const std::string& name, const std::string& script) {
  ChildSpec c;
  c.name = name;
  c.argv = {"/bin/sh", "-c", script};
  c.stdout_path = "/dev/null";
  return c;
}
// Alive and not a zombie (an orphan's zombie may wait a while for its new parent to reap it).
bool alive(pid_t pid) {
  FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (!f) return false;
  char state = 0;
  const int n = std::fscanf(f, "%*d %*s %c", &state);
  std::fclose(f);
  return n == 1 && state != 'Z' && state != 'X';
}
}  // namespace

TEST(Supervisor, ReportsExitCodesAndSignals) {
  Supervisor s;
  s.start(sh("ok", "exit 0"));
  s.start(sh("bad", "exit 3"));
  s.start(sh("killed", "kill -9 $$"));
  const auto exits = s.wait_all(5s);
  ASSERT_EQ(exits.size(), 3u);
  for (const auto& e : exits) {
    if (e.name == "ok") {
      EXPECT_EQ(e.describe(), "exited with code 0");
    }
    if (e.name == "bad") {
      EXPECT_EQ(e.code, 3);
    }
    if (e.name == "killed") {
      EXPECT_EQ(e.signal, SIGKILL);
      EXPECT_NE(e.describe().find("SIGKILL"), std::string::npos);
    }
  }
}

TEST(Supervisor, AProgramThatCannotStartIsAnErrorNamingTheChildAndTheProgram) {
  Supervisor s;
  ChildSpec c = sh("agent-9", "true");
  c.argv = {"/nonexistent/swarm-agent", "--id", "9"};
  try {
    s.start(c);
    ADD_FAILURE() << "a missing program started";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "agent-9: cannot start /nonexistent/swarm-agent: No such file or directory");
  }
  EXPECT_EQ(s.running(), 0u);
}

TEST(Supervisor, StopAllEndsEvenChildrenThatIgnoreSigterm) {
  Supervisor s;
  // Each child says when it is set up (the stubborn one once it ignores SIGTERM).
  const std::string ready = ::testing::TempDir() + "/stop-all-" + std::to_string(::getpid());
  std::remove((ready + ".stubborn").c_str());
  std::remove((ready + ".polite").c_str());
  const pid_t stubborn =
      s.start(sh("stubborn", "trap '' TERM; : > " + ready + ".stubborn; while :; do sleep 0.05; done"));
  const pid_t polite = s.start(sh("polite", ": > " + ready + ".polite; while :; do sleep 0.05; done"));
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (!(std::filesystem::exists(ready + ".stubborn") && std::filesystem::exists(ready + ".polite")) &&
         std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(5ms);
  ASSERT_TRUE(std::filesystem::exists(ready + ".stubborn")) << "the stubborn child never trapped SIGTERM";
  const auto exits = s.stop_all(300ms);
  EXPECT_EQ(exits.size(), 2u);
  for (const auto& e : exits)
    if (e.name == "stubborn") {
      EXPECT_EQ(e.signal, SIGKILL) << "it ignored SIGTERM, so it was killed: " << e.describe();
    }
  EXPECT_EQ(s.running(), 0u);
  EXPECT_FALSE(alive(stubborn));
  EXPECT_FALSE(alive(polite));
}

TEST(Supervisor, ChildrenDieWithTheirSupervisorsProcess) {
  // A forked "launcher" starts a long-running child and is SIGKILLed: the child must go too.
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t launcher = ::fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    Supervisor s;
    // (exec: the child is the sleeper itself, not a shell whose own child would outlive it)
    const pid_t c = s.start(sh("orphan", "exec sleep 30"));
    (void)!::write(fds[1], &c, sizeof c);
    ::pause();
    ::_exit(0);
  }
  pid_t child = 0;
  ASSERT_EQ(::read(fds[0], &child, sizeof child), static_cast<ssize_t>(sizeof child));
  ::kill(launcher, SIGKILL);
  ::waitpid(launcher, nullptr, 0);
  for (const auto until = std::chrono::steady_clock::now() + 10s;
       alive(child) && std::chrono::steady_clock::now() < until;)
    std::this_thread::sleep_for(5ms);
  EXPECT_FALSE(alive(child)) << "child " << child << " outlived its launcher";
  ::close(fds[0]);
  ::close(fds[1]);
}

TEST(Supervisor, TailGivesTheLastLines) {
  const std::string path = ::testing::TempDir() + "/tail.txt";
  {
    FILE* f = std::fopen(path.c_str(), "w");
    for (int i = 1; i <= 10; ++i) std::fprintf(f, "line %d\n", i);
    std::fclose(f);
  }
  EXPECT_EQ(Supervisor::tail(path, 2), "    line 9\n    line 10\n");
}
