// Another vendor's DDS joins a real `swarm run` with nothing but idl/swarm.idl (fastddsgen) and
// deploy/fastdds.xml: a Fast DDS reader receives every recorded sample of the run, each equal to
// what swarm's recorder stored, field by field; a Fast DDS writer's events reach the recorder.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <regex>

#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"
#include "../integration/swarm_process.hpp"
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
  // The world does not wait for outside readers yet (issue 19, --observers): a reader that falls
  // more steps behind than a topic's KEEP_LAST depth loses samples. 5 ms per reading keeps the
  // run at a pace an outside process can follow on a loaded 2-core machine.
  yaml += "\nlatency: {kind: constant, ms: 5}\n";
  return write_scenario(dir, "interop-6.3.2", yaml);
}

}  // namespace

TEST(FastDdsInterop, AFastDdsReaderReceivesEveryRecordedSampleEqualAndTheRecorderStoresAFastDdsWritersEvents) {
  const std::string dir = fresh_dir("interop");
  std::filesystem::create_directories(dir);
  const std::string run_dir = dir + "/run";
  // The run's domain: leased here (as `swarm run` leases one) and handed to everyone.
  const runtime::DomainLease lease;
  const std::string domain = std::to_string(lease.domain());

  // The outside programs start first and the run waits for nothing of theirs: they must be
  // discovered by the run's processes before those write (docs/INTEROP.md, "Joining from the start").
  Child reader = Child::start({interop_bin("swarm-fastdds-reader"), "--profile", profile(), "--domain", domain,
                               "--ready", dir + "/reader.ready", "--run-db", run_dir + "/run.db", "--report",
                               dir + "/interop.json"},
                              dir + "/reader.out");
  ASSERT_TRUE(wait_for_file(dir + "/reader.ready", 30s)) << "the Fast DDS reader did not start";
  // The same reason: the outside reader gets the CPU before the run's processes (root in CI).
  (void)::setpriority(PRIO_PROCESS, static_cast<id_t>(reader.pid), -5);
  constexpr int kEvents = 5;
  Child writer = Child::start({interop_bin("swarm-fastdds-writer"), "--profile", profile(), "--domain", domain,
                               "--events", std::to_string(kEvents), "--source", "4242", "--ready",
                               dir + "/writer.ready"},
                              dir + "/writer.out");
  ASSERT_TRUE(wait_for_file(dir + "/writer.ready", 30s)) << "the Fast DDS writer did not start";

  Child run = Child::start({bin("swarm"), "run", interop_scenario(dir), "--domain", domain, "--quiet", "--json", "--out", run_dir},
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

  ASSERT_TRUE(std::filesystem::exists(dir + "/interop.json")) << "the Fast DDS reader wrote no report (exit " << reader_rc << ")";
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

  // The Fast DDS writer's events are in the recording, and its report makes them complete.
  const std::string db = run_dir + "/run.db";
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM events WHERE source_id = 4242 AND component = 'fastdds' AND kind = "
                           "'interop_probe'"),
            kEvents);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM completeness WHERE topic = 'swarm/event' AND process = 'tool-fastdds' AND "
                           "status = 'complete'"),
            1);
  EXPECT_TRUE(processes_mentioning(run_dir).empty()) << "processes of the run are left";
}
