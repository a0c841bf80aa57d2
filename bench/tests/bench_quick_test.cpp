// `swarm bench --quick --json` as CI runs it: it works, prints one JSON object with every figure
// that the quick subset measures, and each figure is a sane number. No timing
// assertions: these are benchmarks on a shared machine, not timed tests.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench_process.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

using swarm::bench::test::processes_mentioning;
using swarm::bench::test::run;

// A finite number > lo and < hi at `path` ("a/b/c") in j; fails naming the path otherwise.
void expect_number(const json& j, const std::string& path, double lo, double hi) {
  const json* v = &j;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    const std::string key = path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    ASSERT_TRUE(v->is_object() && v->contains(key)) << "the JSON has no key " << path << " (at " << key << ")";
    v = &(*v)[key];
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  ASSERT_TRUE(v->is_number()) << path << " is not a number: " << v->dump();
  const double x = v->get<double>();
  EXPECT_TRUE(std::isfinite(x) && x > lo && x < hi) << path << " = " << x << " is outside (" << lo << ", " << hi << ")";
}

TEST(SwarmBenchQuick, PrintsOneJsonObjectWithEveryFigureBesideRawDdsAndLeavesNothingRunning) {
  const fs::path out = fs::temp_directory_path() / ("swarm-test-bench-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto [rc, stdout_text] =
      run("'" SWARM_BIN_DIR "/swarm' bench --quick --json --out '" + out.string() + "' 2>'" + out.string() + ".err'");
  ASSERT_EQ(rc, 0) << "swarm bench --quick --json failed; see " << out << ".err";
  const json r = json::parse(stdout_text, nullptr, false);
  ASSERT_FALSE(r.is_discarded()) << "stdout is not one JSON object:\n" << stdout_text;

  // (a) round trip beside the raw ping-pong.
  expect_number(r, "roundtrip_us/median", 0.0, 1e6);
  expect_number(r, "roundtrip_us/p99", 0.0, 1e7);
  expect_number(r, "raw_roundtrip_us/median", 0.0, 1e6);
  expect_number(r, "raw_roundtrip_us/p99", 0.0, 1e7);
  expect_number(r, "ratio_median", 0.0, 1e4);
  EXPECT_LE(r["roundtrip_us"]["median"].get<double>(), r["roundtrip_us"]["p99"].get<double>());
  // ... and beside Cyclone's own ddsperf ping-pong (deploy/install-deps.sh installs cyclonedds-tools).
  for (const char* mode : {"listener", "waitset"}) {
    const std::string k = std::string("ddsperf_roundtrip_us/") + mode;
    expect_number(r, k + "/median_us", 0.0, 1e6);
    expect_number(r, k + "/p99_us", 0.0, 1e7);
    expect_number(r, k + "/roundtrips", 1.0, 1e9);
    // The evidence that ddsperf's printed figures are half round trips, reported in every run
    // (its value is held to a captured run by DdsperfPing.CountsTwiceThePrintedLatency...).
    expect_number(r, k + "/printed_median_us", 0.0, 1e6);
    expect_number(r, k + "/roundtrip_time_share", 0.0, 10.0);
  }
  expect_number(r, "ratio_median_ddsperf", 0.0, 1e5);
  // Whether idle cores polled during (a) and (b), and if not, why: where the PM QoS file can be
  // written (root, as in CI), they did.
  ASSERT_TRUE(r.contains("cpu_idle") && r["cpu_idle"].contains("poll")) << r.dump();
  if (::access("/dev/cpu_dma_latency", W_OK) == 0)
    EXPECT_TRUE(r["cpu_idle"]["poll"].get<bool>()) << r["cpu_idle"].dump();
  if (!r["cpu_idle"]["poll"].get<bool>()) EXPECT_TRUE(r["cpu_idle"].contains("why")) << r["cpu_idle"].dump();
  // (b) injected latency accuracy (quick: 1 ms only).
  expect_number(r, "latency_accuracy/1ms/abs_error_us/p50", -1e-9, 1e6);
  expect_number(r, "latency_accuracy/1ms/abs_error_us/p99", -1e-9, 1e7);
  expect_number(r, "latency_accuracy/1ms/raw_abs_error_us/p50", -1e-9, 1e6);
  expect_number(r, "latency_accuracy/1ms/raw_abs_error_us/p99", -1e-9, 1e7);
  // (c) lock-step steps per second, swarm and raw, for 3 and 16 agents.
  for (const char* n : {"3", "16"}) {
    expect_number(r, std::string("lockstep/") + n + "/steps_per_s", 0.0, 1e6);
    expect_number(r, std::string("lockstep/") + n + "/raw_steps_per_s", 0.0, 1e6);
    expect_number(r, std::string("lockstep/") + n + "/ratio", 0.0, 1e4);
  }
  // (d) wall-clock deadline misses (quick: 8 agents at 10 and 50 Hz), swarm and raw.
  for (const std::string hz : {"10hz", "50hz"}) {
    expect_number(r, "wallclock/" + hz + "/misses_per_10k", -1e-9, 1e4 + 1);
    expect_number(r, "wallclock/" + hz + "/raw_misses_per_10k", -1e-9, 1e4 + 1);
    expect_number(r, "wallclock/" + hz + "/agent_steps", 1.0, 1e9);
  }
  // (e) start-up and RSS per agent, swarm and raw, for 16 processes.
  expect_number(r, "startup/16/ready_s", 0.0, 600.0);
  expect_number(r, "startup/16/rss_mb", 1.0, 1000.0);
  expect_number(r, "startup/16/raw/ready_s", 0.0, 600.0);
  expect_number(r, "startup/16/raw/rss_mb", 1.0, 1000.0);
  expect_number(r, "startup/16/ratio_ready", 0.0, 1e4);
  // (i) a wall-clock agent's CPU while the world waits (quick: over 2 s).
  expect_number(r, "idle_wait/cpu_s", -1e-9, 1e3);
  expect_number(r, "idle_wait/cpu_per_s", -1e-9, 1e3);
  expect_number(r, "idle_wait/wall_s", 1.0, 1e3);
  // (j) in-process sweeps (quick: 1,000 gradient agents, 240 agents forming groups): every
  // episode ran and took steps.
  for (const std::string k : {"gradient", "many_groups_240"}) {
    expect_number(r, "sweep/" + k + "/episodes_per_min", 1e-9, 1e9);
    expect_number(r, "sweep/" + k + "/mean_steps", 1.0, 1e6);
    expect_number(r, "sweep/" + k + "/failed", -1e-9, 1e-9);
  }
  expect_number(r, "machine/cores", 0.0, 1e4);

  EXPECT_EQ(processes_mentioning(out.string()), 0) << "a process of the bench is still running";
  fs::remove_all(out);
  fs::remove(out.string() + ".err");
}

}  // namespace
