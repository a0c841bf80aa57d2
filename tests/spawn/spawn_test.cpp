// swarm_spawn: a started program's exit code, signal and output, and a clear error when it cannot
// be started.
#include "swarm/spawn/spawn.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace swarm::spawn;

namespace {
Spec sh(const std::string& script) {
  Spec s;
  s.argv = {"/bin/sh", "-c", script};
  return s;
}
std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
std::string temp_path(const std::string& name) {
  const std::string p = ::testing::TempDir() + "/spawn-" + name + "-" + std::to_string(::getpid());
  std::remove(p.c_str());
  return p;
}
}  // namespace

TEST(Spawn, RunGivesTheExitCodeAndTheOutputOfStdoutAndStderrTogether) {
  const Captured c = run(sh("echo out; echo err >&2; exit 3"));
  EXPECT_EQ(c.exit.code, 3);
  EXPECT_EQ(c.exit.signal, 0);
  EXPECT_EQ(c.output, "out\nerr\n");
}

TEST(Spawn, RunFeedsItsInputToTheProgramsStdinEvenWhenItIsLargerThanAPipe) {
  std::string input;
  for (int i = 0; i < 100000; ++i) input += "line " + std::to_string(i) + "\n";  // ~1 MB, many pipe buffers
  Spec cat;
  cat.argv = {"/bin/cat"};
  const Captured c = run(cat, input);
  EXPECT_EQ(c.exit.code, 0);
  EXPECT_EQ(c.output.size(), input.size());
  EXPECT_TRUE(c.output == input);
}

TEST(Spawn, AProgramKilledByASignalEndsWithThatSignalAndNoExitCode) {
  const pid_t pid = start(sh("kill -9 $$"));
  const Exit e = wait(pid);
  EXPECT_EQ(e.signal, SIGKILL);
  EXPECT_EQ(e.code, -1);
  EXPECT_EQ(e.describe(), "killed by signal 9 (SIGKILL)");
  EXPECT_EQ((Exit{2, 0}.describe()), "exited with code 2");
}

TEST(Spawn, AMissingProgramIsASpawnErrorThatNamesItAndWhy) {
  Spec s;
  s.argv = {"/nonexistent/swarm-nothing", "--flag"};
  for (const bool capture : {false, true}) {
    try {
      if (capture)
        (void)run(s);
      else
        (void)start(s);
      ADD_FAILURE() << "a missing program started";
    } catch (const SpawnError& e) {
      EXPECT_EQ(e.failure(), Failure::Exec);
      EXPECT_EQ(e.error(), ENOENT);
      EXPECT_EQ(std::string(e.what()), "cannot start /nonexistent/swarm-nothing: No such file or directory");
    }
  }
  Spec none;
  try {
    (void)start(none);
    ADD_FAILURE() << "an empty argv started";
  } catch (const SpawnError& e) {
    EXPECT_EQ(e.failure(), Failure::EmptyArgv);
  }
}

TEST(Spawn, ANamespaceOrAnOutputFileThatCannotBeOpenedIsASpawnErrorNamingIt) {
  Spec in_ns = sh("true");
  in_ns.netns_path = "/nonexistent/netns";
  try {
    (void)run(in_ns);
    ADD_FAILURE() << "started in a namespace that is not there";
  } catch (const SpawnError& e) {
    EXPECT_EQ(e.failure(), Failure::Netns);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/netns"), std::string::npos) << e.what();
  }
  Spec to_file = sh("true");
  to_file.stdout_path = "/nonexistent/dir/out.txt";
  try {
    (void)start(to_file);
    ADD_FAILURE() << "started with an output file that cannot be opened";
  } catch (const SpawnError& e) {
    EXPECT_EQ(e.failure(), Failure::OutputFile);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/out.txt"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)run(to_file), std::invalid_argument) << "run captures the output itself";
}

TEST(Spawn, StartAppendsToTheOutputFilesAndGivesAnEmptyStdin) {
  const std::string out = temp_path("out"), err = temp_path("err");
  std::ofstream(out) << "before\n";
  Spec s = sh("echo out; echo err >&2; cat; echo done");
  s.stdout_path = out;
  s.stderr_path = err;
  const Exit e = wait(start(s));
  EXPECT_EQ(e.code, 0);
  EXPECT_EQ(read_file(out), "before\nout\ndone\n") << "appended; cat read an empty stdin";
  EXPECT_EQ(read_file(err), "err\n");
  std::remove(out.c_str());
  std::remove(err.c_str());
}

TEST(Spawn, TheEnvironmentGetsTheOverridesAndKeepsTheRest) {
  ::setenv("SWARM_SPAWN_KEPT", "kept", 1);
  ::setenv("SWARM_SPAWN_SET", "old", 1);
  Spec s = sh("echo $SWARM_SPAWN_KEPT $SWARM_SPAWN_SET $SWARM_SPAWN_NEW");
  s.env = {"SWARM_SPAWN_SET=new", "SWARM_SPAWN_NEW=x=y"};
  EXPECT_EQ(run(s).output, "kept new x=y\n");
  EXPECT_STREQ(std::getenv("SWARM_SPAWN_SET"), "old") << "only the child's";
}

TEST(Spawn, EveryChildLeadsAProcessGroupOfItsOwnAndTryWaitWaitsForItsEnd) {
  // The child waits for a line on a fifo: it runs until this test writes one.
  const std::string fifo = temp_path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const pid_t pid = start(sh("read line < " + fifo));
  EXPECT_EQ(::getpgid(pid), pid);
  EXPECT_FALSE(try_wait(pid).has_value()) << "it waits for a line on the fifo";
  std::ofstream(fifo) << "go\n";
  const Exit e = wait(pid);
  EXPECT_EQ(e.code, 0);
  EXPECT_FALSE(try_wait(pid).has_value()) << "reaped once";
  std::remove(fifo.c_str());
}
