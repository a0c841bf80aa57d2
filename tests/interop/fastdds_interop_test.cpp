// Another vendor's DDS joins a real `swarm run` with nothing but idl/swarm.idl (fastddsgen) and
// deploy/fastdds.xml: a Fast DDS reader receives every recorded sample of the run, each equal to
// what swarm's recorder stored, field by field; a Fast DDS writer's events reach the recorder.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <sstream>

#include "../integration/swarm_process.hpp"
#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

std::string profile() { return std::string(SWARM_SOURCE_DIR) + "/deploy/fastdds.xml"; }
std::string interop_bin(const std::string& name) { return std::string(SWARM_INTEROP_BIN_DIR) + "/" + name; }

bool wait_for_file(const std::string& path, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(path)) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// One number from the run's database (recorder::scalar over a read-only RunDatabase).
std::int64_t count_rows(const std::string& db_path, const std::string& sql) {
  recorder::RunDatabase db(db_path, recorder::RunDatabase::Mode::ReadOnly);
  return recorder::scalar(db.handle(), sql);
}

// Sec. 6.3.2's run (3 agents that switch to a cooperative group near step 81 and back near 259),
// cut at 280 steps: poses, readings, measurements, clock, group messages, group states, estimates,
// switches and events all occur.
std::string interop_scenario(const std::string& dir) {
  std::ifstream f(scenario_path("thesis-6.3.2-mu1.3"));
  std::string yaml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  yaml = std::regex_replace(yaml, std::regex("max_steps: 600"), "max_steps: 280");
  yaml = std::regex_replace(yaml, std::regex("name: thesis-6.3.2-mu1.3"), "name: interop-6.3.2");
  // The world waits for the outside reader to match before its first step (--observers 1), not
  // for it to keep up afterwards: a reader that falls more steps behind than a topic's KEEP_LAST
  // depth loses samples. 5 ms per reading keeps the run at a pace an outside process can follow
  // on a loaded 2-core machine.
  yaml += "\nlatency: {kind: constant, ms: 5}\n";
  return write_scenario(dir, "interop-6.3.2", yaml);
}

// The local addresses ("ADDR:PORT", hex as the kernel prints them) of the UDP sockets that
// process `pid` holds, from /proc/PID/fd and /proc/PID/net/udp and udp6 ("udp6 ..." marks an
// IPv6 one), and the files of /dev/shm it holds open (a shared-memory transport's segments).
struct Sockets {
  std::vector<std::string> udp;
  std::vector<std::string> shm;
};
Sockets sockets_of(pid_t pid) {
  Sockets out;
  std::set<std::string> inodes;
  for (const auto& e : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd")) {
    std::error_code ec;
    const std::string target = std::filesystem::read_symlink(e.path(), ec).string();
    if (target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
    if (target.rfind("/dev/shm/", 0) == 0) out.shm.push_back(target);
  }
  for (const std::string table : {"udp", "udp6"}) {
    std::ifstream f("/proc/" + std::to_string(pid) + "/net/" + table);
    std::string line;
    std::getline(f, line);  // the header
    while (std::getline(f, line)) {
      std::istringstream in(line);
      const std::vector<std::string> col{std::istream_iterator<std::string>(in), {}};
      if (col.size() > 9 && inodes.count(col[9])) out.udp.push_back(table == "udp" ? col[1] : "udp6 " + col[1]);
    }
  }
  return out;
}

}  // namespace

// deploy/fastdds.xml keeps Fast DDS on loopback: every UDP socket of a participant made from it
// is bound to 127.0.0.1 (0100007F), none is IPv6 or on 0.0.0.0, and no shared-memory segment is
// open (the builtin transports are off).
TEST(FastDdsInterop, TheShippedFastDdsProfileBindsEverySocketToLoopbackOnly) {
  const std::string dir = fresh_dir("interop-loopback");
  std::filesystem::create_directories(dir);
  const runtime::DomainLease lease;
  Child reader = Child::start(
      {interop_bin("swarm-fastdds-reader"), "--profile", profile(), "--domain", std::to_string(lease.domain()),
       "--ready", dir + "/reader.ready", "--run-db", dir + "/no-run.db", "--report", dir + "/interop.json"},
      dir + "/reader.out");
  ASSERT_TRUE(wait_for_file(dir + "/reader.ready", 30s))
      << "the Fast DDS reader did not start: " << read_text(dir + "/reader.out");
  const Sockets s = sockets_of(reader.pid);
  ::kill(reader.pid, SIGTERM);
  reader.wait(10s);
  ASSERT_FALSE(s.udp.empty()) << "no UDP socket found for the reader";
  for (const auto& a : s.udp) EXPECT_EQ(a.substr(0, 9), "0100007F:") << "a socket not bound to 127.0.0.1: " << a;
  EXPECT_TRUE(s.shm.empty()) << "shared memory open: " << s.shm.front();
}

// Every sample of a run reaches an outside reader started before it: `--observers 1` makes the
// world's first step wait until the reader has matched the world's writers and every agent has
// said (agent_observed) that the reader has matched its writers and acknowledged its step-0 pose
// (each process discovers the reader on its own; before the agents' gate, agent 1's poses and
// measurements once reached the reader only from about step 100 on).
TEST(FastDdsInterop, AFastDdsReaderReceivesEveryRecordedSampleEqualAndTheRecorderStoresAFastDdsWritersEvents) {
  const std::string dir = fresh_dir("interop");
  std::filesystem::create_directories(dir);
  const std::string run_dir = dir + "/run";
  // The run's domain: leased here (as `swarm run` leases one) and handed to everyone.
  const runtime::DomainLease lease;
  const std::string domain = std::to_string(lease.domain());

  // The outside programs start first, and the world's first step waits until the reader is
  // matched (--observers 1; docs/INTEROP.md, "Joining from the start").
  Child reader =
      Child::start({interop_bin("swarm-fastdds-reader"), "--profile", profile(), "--domain", domain, "--ready",
                    dir + "/reader.ready", "--run-db", run_dir + "/run.db", "--report", dir + "/interop.json"},
                   dir + "/reader.out");
  ASSERT_TRUE(wait_for_file(dir + "/reader.ready", 30s)) << "the Fast DDS reader did not start";
  // The same reason: the outside reader gets the CPU before the run's processes (root in CI).
  (void)::setpriority(PRIO_PROCESS, static_cast<id_t>(reader.pid), -5);
  constexpr int kEvents = 5;
  Child writer =
      Child::start({interop_bin("swarm-fastdds-writer"), "--profile", profile(), "--domain", domain, "--events",
                    std::to_string(kEvents), "--source", "4242", "--ready", dir + "/writer.ready"},
                   dir + "/writer.out");
  ASSERT_TRUE(wait_for_file(dir + "/writer.ready", 30s)) << "the Fast DDS writer did not start";

  Child run = Child::start({bin("swarm"), "run", interop_scenario(dir), "--domain", domain, "--observers", "1",
                            "--quiet", "--json", "--out", run_dir},
                           dir + "/run.out");
  const int run_rc = run.wait(120s);
  ::kill(writer.pid, SIGTERM);
  EXPECT_EQ(writer.wait(30s), 0) << "the Fast DDS writer failed";
  ::kill(reader.pid, SIGTERM);
  const int reader_rc = reader.wait(60s);
  // 280 steps end the run before it converges: exit 1 with reason max_steps is its normal end.
  ASSERT_TRUE(run_rc == 0 || run_rc == 1) << run.output();
  const json summary = json::parse(run.output(), nullptr, false);
  ASSERT_TRUE(summary.is_object()) << run.output();
  EXPECT_EQ(summary.value("reason", ""), "max_steps") << run.output();
  // The world's gate found the reader (and did not give up on it).
  const std::string field_log = read_text(run_dir + "/field_service.log");
  EXPECT_NE(field_log.find("1 outside observer(s) ready"), std::string::npos) << field_log;
  EXPECT_NE(field_log.find("the writers of 3 agent(s) matched by them"), std::string::npos) << field_log;

  ASSERT_TRUE(std::filesystem::exists(dir + "/interop.json"))
      << "the Fast DDS reader wrote no report (exit " << reader_rc << ")";
  const json report = read_json(dir + "/interop.json");
  std::cout << "Fast DDS reader against run.db:\n";
  for (const auto& [topic, t] : report["topics"].items())
    std::cout << "  " << topic << ": received " << t["received"] << ", recorded " << t["recorded"] << ", "
              << t["values"] << " values compared, " << t["mismatches"] << " mismatches\n";
  std::cout << "  total: " << report["total"].dump() << "\n";
  for (const auto& [topic, t] : report["topics"].items()) {
    EXPECT_EQ(t["received"], t["recorded"]) << topic << ": " << t.dump();
    EXPECT_EQ(t["mismatches"], 0) << topic << ": " << t.dump();
    EXPECT_EQ(t["missing"], 0) << topic << ": " << t.dump();
    EXPECT_EQ(t["extra"], 0) << topic << ": " << t.dump();
  }
  // The run produced every kind of sample this test is about.
  for (const char* topic : {"swarm/pose", "swarm/reading", "swarm/measurement", "swarm/clock", "swarm/group/msg",
                            "swarm/group/state", "swarm/group/estimate", "swarm/switch", "swarm/event"})
    EXPECT_GT(report["topics"][topic]["recorded"].get<int>(), 0) << topic << " has no sample in this run";
  EXPECT_EQ(reader_rc, 0);

  // Every agent's gate found the reader (and did not give up on it).
  const std::string db = run_dir + "/run.db";
  EXPECT_EQ(
      count_rows(db,
                 "SELECT count(*) FROM events WHERE kind = 'agent_observed' AND json_extract(detail, '$.matched') = 1"),
      3);
  // The Fast DDS writer's events are in the recording, and its report makes them complete.
  EXPECT_EQ(count_rows(db,
                       "SELECT count(*) FROM events WHERE source_id = 4242 AND component = 'fastdds' AND kind = "
                       "'interop_probe'"),
            kEvents);
  EXPECT_EQ(count_rows(db,
                       "SELECT count(*) FROM completeness WHERE topic = 'swarm/event' AND process = 'tool-fastdds' AND "
                       "status = 'complete'"),
            1);
  EXPECT_TRUE(processes_mentioning(run_dir).empty()) << "processes of the run are left";
}

// A Fast DDS program takes the place of agent 1 (agents.external: [1]): `swarm run` starts agent 0
// only, the world waits for the outside agent's first pose, and the lock-step run goes to its end
// with the outside agent answering every step; its poses and measurements are recorded in full and
// the run has no invariant violation and no rejected sample.
// It also shows why the world holds an external agent's readings until the recorder has matched
// its measurement writer: without that hold the recorder lost the agent's step-0 measurement in 4
// of 12 runs (a Cyclone trace showed the sample arriving from a writer the recorder had not yet
// discovered, and the writer's first heartbeat then marking it as history).
TEST(FastDdsInterop, AFastDdsProgramTakesThePlaceOfAnExternalAgentInALockStepRun) {
  const std::string dir = fresh_dir("interop-external");
  std::filesystem::create_directories(dir);
  const std::string run_dir = dir + "/run";
  const runtime::DomainLease lease;
  const std::string domain = std::to_string(lease.domain());
  constexpr int kSteps = 60;
  const std::string scenario = write_scenario(dir, "external-agent", R"(name: external-agent
seed: 5
field: {kind: bowl, center: [10, 10], weights: [1, 2]}
noise: {kind: gaussian, sigma: 0.01}
agents:
  positions: [[0, 0], [1, 0]]
  max_step: 0.5
  external: [1]
strategy: {type: gradient, step: 0.5, perturbation: 0.01}
clock: {mode: lockstep, dt: 0.1, step_timeout_s: 5}
stop: {max_steps: )" + std::to_string(kSteps) + "}\n");

  Child agent = Child::start({interop_bin("swarm-fastdds-agent"), "--profile", profile(), "--domain", domain, "--id",
                              "1", "--start", "1,0", "--velocity", "0.05,0.05", "--ready", dir + "/agent.ready",
                              "--report", dir + "/agent.json", "--wait-recorder", "30"},
                             dir + "/agent.out");
  ASSERT_TRUE(wait_for_file(dir + "/agent.ready", 30s)) << "the Fast DDS agent did not start";
  Child run = Child::start({bin("swarm"), "run", scenario, "--domain", domain, "--quiet", "--json", "--out", run_dir},
                           dir + "/run.out");
  const int run_rc = run.wait(120s);
  const int agent_rc = agent.wait(30s);
  ASSERT_TRUE(run_rc == 0 || run_rc == 1) << run.output();
  const json summary = json::parse(run.output(), nullptr, false);
  ASSERT_TRUE(summary.is_object()) << run.output();
  EXPECT_EQ(summary.value("reason", ""), "max_steps") << run.output();
  EXPECT_EQ(summary.value("steps", 0), kSteps);
  EXPECT_EQ(summary["invariant_violations"], 0) << summary["violations"].dump();
  EXPECT_EQ(summary["rejected"]["total"], 0) << summary["rejected"].dump();
  EXPECT_TRUE(summary["recording"].value("complete", false)) << summary["recording"].dump();
  EXPECT_TRUE(summary["agents"][1].value("external", false)) << summary["agents"].dump();
  EXPECT_EQ(agent_rc, 0) << read_text(dir + "/agent.out");

  // Every step of the outside agent is in the record, and so is every one of its measurements.
  const std::string db = run_dir + "/run.db";
  EXPECT_EQ(count_rows(db, "SELECT count(DISTINCT step) FROM poses WHERE agent_id = 1"), kSteps + 1);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM readings WHERE agent_id = 1"), kSteps + 1);
  EXPECT_GT(count_rows(db, "SELECT count(*) FROM measurements WHERE agent_id = 1"), kSteps - 1);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM completeness WHERE process = 'agent-1' AND status != 'complete'"), 0);
  EXPECT_EQ(count_rows(db,
                       "SELECT count(*) FROM completeness WHERE process = 'agent-1' AND topic = 'swarm/pose' AND "
                       "status = 'complete'"),
            1);
  // swarm run started agent 0's process only.
  EXPECT_FALSE(std::filesystem::exists(run_dir + "/agent-1.log"));
  EXPECT_TRUE(processes_mentioning(run_dir).empty()) << "processes of the run are left";
}

// --observers with nobody outside: each agent waits observers.timeout_s for the observer before
// its first pose, gives up and says so; the world then starts without waiting again (about
// observers.timeout_s after its start, not twice that) and its log names what was missing; the
// run itself is not harmed.
TEST(FastDdsInterop, AWorldThatWaitsForAnObserverThatNeverComesStartsAfterItsTimeoutAndSaysWhy) {
  const std::string dir = fresh_dir("interop-no-observer");
  std::filesystem::create_directories(dir);
  const std::string run_dir = dir + "/run";
  Child run = Child::start({bin("swarm"), "run", "bowl", "--observers", "1", "--set", "observers.timeout_s=1",
                            "--max-steps", "20", "--quiet", "--json", "--out", run_dir},
                           dir + "/run.out");
  const int rc = run.wait(60s);
  ASSERT_TRUE(rc == 0 || rc == 1) << run.output();
  const json summary = json::parse(run.output(), nullptr, false);
  ASSERT_TRUE(summary.is_object()) << run.output();
  EXPECT_EQ(summary.value("steps", 0), 20) << run.output();
  const std::string log = read_text(run_dir + "/field_service.log");
  EXPECT_NE(log.find("0 of 1 outside observer(s) ready after"), std::string::npos) << log;
  EXPECT_NE(log.find("no other outside participant is in the domain"), std::string::npos) << log;
  EXPECT_NE(log.find("the agents gave up on them"), std::string::npos) << log;
  const json field = read_json(run_dir + "/field_service.report.json");
  const double first_step_s = field["stepping"].value("first_step_s", 0.0);
  EXPECT_GE(first_step_s, 1.0) << field.dump();  // (the agents' first poses came after their wait)
  // Each agent waited for the observer before its first pose, gave up, and said so.
  for (int id = 0; id < 3; ++id) {
    const std::string name = "agent-" + std::to_string(id);
    const json agent = read_json(run_dir + "/" + name + ".report.json");
    EXPECT_GE(agent.value("observers_wait_s", 0.0), 1.0) << agent.dump();
    const std::string agent_log = read_text(run_dir + "/" + name + ".log");
    EXPECT_NE(agent_log.find("agent " + std::to_string(id) + ": 0 of 1 outside observer(s) matched by its writers"),
              std::string::npos)
        << agent_log;
  }
}
