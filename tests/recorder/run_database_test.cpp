#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"

namespace fs = std::filesystem;
using namespace swarm;
using recorder::RunDatabase;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("swarm-recorder-test-" + std::to_string(::getpid()) + "-" +
                                        std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string db() const { return (path / "run.db").string(); }
};

std::int64_t count(sqlite3* db, const std::string& table) {
  return recorder::scalar(db, "SELECT count(*) FROM " + table);
}

msg::Pose pose(msg::AgentId a, msg::Step k) {
  msg::Pose p;
  p.agent_id = a;
  p.step = k;
  p.position = Vec3(1.0 * k, 2.0 * a, 0.0);
  p.mode = msg::Mode::Individual;
  return p;
}

}  // namespace

TEST(RunDatabase, RoundTripsEverySampleWithTheRightCountsPerTable) {
  TempDir t;
  {
    RunDatabase db(t.db(), RunDatabase::Mode::Create, {});
    db.begin_run({"bowl", "name: bowl\n", 7, "swarm run bowl", "0.1.0", "Cyclone DDS 0.10.2", 100.0});
    for (msg::AgentId a = 0; a < 3; ++a)
      for (msg::Step k = 0; k < 10; ++k) {
        db.add(pose(a, k));
        msg::Reading r;
        r.agent_id = a;
        r.step = k;
        r.deliver_step = k + 1;
        r.value = 3.0;
        db.add(r);
        msg::Measurement m;
        m.agent_id = a;
        m.step = k;
        m.bearings = {0.1, 0.2};
        db.add(m);
      }
    db.add(msg::Clock{0, 5, 0.5, 0.1, 3, true, false, ""});
    msg::GroupMessage gm;
    gm.sender = 1;
    gm.members = {0, 1, 2};
    db.add(gm);
    msg::GroupState gs;
    gs.group_id = 9;
    gs.members = {0, 1, 2};
    gs.estimator_id = 0;
    db.add(gs);
    msg::GroupEstimate ge;
    ge.group_id = 9;
    ge.state = {1, 2, 3};
    ge.covariance = {1, 0, 0, 0, 2, 0, 0, 0, 3};
    db.add(ge);
    db.add(msg::SwitchRequest{});
    db.add(msg::Event{0, 1, 3, 0.3, "field_service", "world_started", 0, "{}"});
    db.add(msg::Event{0, 2, 4, 0.4, "launcher", "fault_injected", 0, R"({"fault":"kill","target":"agent-1"})"});
    db.add(msg::TargetState{});
    db.add(msg::PublisherReport{"agent-0", 42, {{"swarm/pose", 10, 0, 0}, {"swarm/measurement", 10, 0, 0}}});
    db.end_run(200.0, "done");
    EXPECT_EQ(db.counts().at({"swarm/pose", "agent-1"}), 10u);
    EXPECT_EQ(db.counts().at({"swarm/reading", "field_service"}), 30u);
  }
  RunDatabase db(t.db(), RunDatabase::Mode::ReadOnly);
  sqlite3* h = db.handle();
  EXPECT_EQ(count(h, "runs"), 1);
  EXPECT_EQ(count(h, "poses"), 30);
  EXPECT_EQ(count(h, "readings"), 30);
  EXPECT_EQ(count(h, "measurements"), 30);
  EXPECT_EQ(count(h, "clock"), 1);
  EXPECT_EQ(count(h, "group_messages"), 1);
  EXPECT_EQ(count(h, "group_states"), 1);
  EXPECT_EQ(count(h, "estimates"), 1);
  EXPECT_EQ(count(h, "switches"), 1);
  EXPECT_EQ(count(h, "events"), 2);
  EXPECT_EQ(count(h, "faults"), 1);
  EXPECT_EQ(count(h, "targets"), 1);
  EXPECT_EQ(count(h, "publisher_reports"), 2);
  EXPECT_EQ(count(h, "agents"), 3);
  EXPECT_EQ(recorder::scalar(h, "SELECT last_step FROM agents WHERE agent_id = 2"), 9);
  EXPECT_EQ(recorder::scalar(h, "SELECT covariance_trace FROM estimates"), 6);
  recorder::Query q(h, "SELECT scenario_name, seed, command_line, end_reason, kind, target FROM runs, faults");
  ASSERT_TRUE(q.next());
  EXPECT_EQ(q.s(0), "bowl");
  EXPECT_EQ(q.i(1), 7);
  EXPECT_EQ(q.s(2), "swarm run bowl");
  EXPECT_EQ(q.s(3), "done");
  EXPECT_EQ(q.s(4), "kill");
  EXPECT_EQ(q.s(5), "agent-1");
  recorder::Query m(h, "SELECT bearings, writer FROM measurements LIMIT 1");
  ASSERT_TRUE(m.next());
  EXPECT_EQ(m.s(0), "[0.1,0.2]");
  EXPECT_EQ(m.s(1), "agent-0");
}

TEST(RunDatabase, CompletenessSaysRecordedEverythingWhenCountsMatch) {
  TempDir t;
  RunDatabase db(t.db(), RunDatabase::Mode::Create, {});
  db.begin_run({});
  for (msg::Step k = 0; k < 5; ++k) db.add(pose(0, k));
  db.add(msg::PublisherReport{"agent-0", 1, {{"swarm/pose", 5, 0, 0}, {"swarm/reading", 0, 5, 0}}});
  const auto rows = db.check_completeness();
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].status, "complete");
  EXPECT_TRUE(recorder::completeness_json(rows)["recorded_everything"].get<bool>());
}

TEST(RunDatabase, CompletenessNamesWhatIsMissingPerTopicAndProcess) {
  TempDir t;
  RunDatabase db(t.db(), RunDatabase::Mode::Create, {});
  db.begin_run({});
  for (msg::Step k = 0; k < 4; ++k) db.add(pose(3, k));
  db.add(msg::PublisherReport{"agent-3", 1, {{"swarm/pose", 6, 0, 0}, {"swarm/measurement", 2, 0, 0}}});
  const auto j = recorder::completeness_json(db.check_completeness());
  EXPECT_FALSE(j["recorded_everything"].get<bool>());
  ASSERT_EQ(j["missing"].size(), 2u);
  EXPECT_EQ(j["missing"][0], "2 of 2 swarm/measurement samples from agent-3");
  EXPECT_EQ(j["missing"][1], "2 of 6 swarm/pose samples from agent-3");
  EXPECT_EQ(recorder::scalar(db.handle(), "SELECT sum(missing) FROM completeness"), 4);
}

TEST(RunDatabase, CompletenessUsesReportFilesForTopicsThePublisherReportLeavesOut) {
  TempDir t;
  {
    std::ofstream f(t.path / "agent-0.report.json");
    f << R"({"process":"agent-0","topics":{"swarm/event":{"written":2},"swarm/pose":{"written":99}}})";
  }
  RunDatabase db(t.db(), RunDatabase::Mode::Create, {});
  db.begin_run({});
  db.add(pose(0, 0));
  db.add(msg::Event{1, 1, 0, 0.0, "agent", "agent_ready", 0, "{}"});
  db.add(msg::PublisherReport{"agent-0", 1, {{"swarm/pose", 1, 0, 0}}});
  const auto rows = db.check_completeness(recorder::read_report_files(t.path.string()));
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& c : rows) {
    if (c.topic == "swarm/pose") {
      EXPECT_EQ(c.status, "complete");  // the PublisherReport wins over the file
    }
    if (c.topic == "swarm/event") {
      EXPECT_EQ(c.published, 2);
      EXPECT_EQ(c.status, "missing");
    }
  }
}

TEST(RunDatabase, SamplesOfAProcessWithoutAReportAreUnverified) {
  TempDir t;
  RunDatabase db(t.db(), RunDatabase::Mode::Create, {});
  db.begin_run({});
  db.add(pose(5, 0));
  const auto j = recorder::completeness_json(db.check_completeness());
  EXPECT_TRUE(j["recorded_everything"].get<bool>());
  ASSERT_EQ(j["unverified"].size(), 1u);
  EXPECT_EQ(j["unverified"][0], "swarm/pose from agent-5");
}

TEST(RunDatabase, CommitsInBatchesThatOtherReadersSee) {
  TempDir t;
  RunDatabase db(t.db(), RunDatabase::Mode::Create, {10, std::chrono::hours(1)});
  db.begin_run({});
  for (msg::Step k = 0; k < 25; ++k) db.add(pose(0, k));
  RunDatabase reader(t.db(), RunDatabase::Mode::ReadOnly);
  EXPECT_EQ(count(reader.handle(), "poses"), 20);  // two batches of 10 committed, 5 pending
  db.flush();
  EXPECT_EQ(count(reader.handle(), "poses"), 25);
}

TEST(RunDatabase, RefusesToCreateOverAnExistingFileOrOpenANonRunDatabase) {
  TempDir t;
  { RunDatabase db(t.db(), RunDatabase::Mode::Create, {}); }
  EXPECT_THROW(RunDatabase(t.db(), RunDatabase::Mode::Create, {}), recorder::DatabaseError);
  const std::string other = (t.path / "other.db").string();
  {
    sqlite3* h = nullptr;
    sqlite3_open(other.c_str(), &h);
    sqlite3_exec(h, "CREATE TABLE x (a)", nullptr, nullptr, nullptr);
    sqlite3_close(h);
  }
  EXPECT_THROW(RunDatabase(other, RunDatabase::Mode::ReadOnly), recorder::DatabaseError);
  EXPECT_THROW(RunDatabase((t.path / "none.db").string(), RunDatabase::Mode::ReadOnly), recorder::DatabaseError);
  EXPECT_EQ(recorder::resolve_run_db(t.path.string()), t.db());
  EXPECT_THROW(recorder::resolve_run_db((t.path / "nope").string()), recorder::DatabaseError);
}

TEST(RunDatabase, AWriterKilledWithSigkillMidBatchLeavesAConsistentReadableDatabase) {
  TempDir t;
  const std::string path = t.db();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Writes forever in batches of 100 rows.
    RunDatabase db(path, RunDatabase::Mode::Create, {100, std::chrono::hours(1)});
    db.begin_run({"kill", "", 1, "", "", "", 0.0});
    for (msg::Step k = 0;; ++k) db.add(pose(static_cast<msg::AgentId>(k % 7), k));
    ::_exit(0);
  }
  // Wait until a few batches are committed, then kill it mid-batch.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::int64_t seen = 0;
  while (std::chrono::steady_clock::now() < deadline && seen < 5000) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    try {
      RunDatabase r(path, RunDatabase::Mode::ReadOnly);
      seen = count(r.handle(), "poses");
    } catch (const std::exception&) {}
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_GE(seen, 5000);
  ASSERT_TRUE(fs::exists(path + "-wal"));  // the WAL was not checkpointed away by a clean close
  RunDatabase db(path, RunDatabase::Mode::Open);
  recorder::Query ic(db.handle(), "PRAGMA integrity_check");
  ASSERT_TRUE(ic.next());
  EXPECT_EQ(ic.s(0), "ok");
  const auto n = count(db.handle(), "poses");
  EXPECT_GE(n, seen);
  EXPECT_EQ(n % 100, 0);  // whole batches only
  EXPECT_EQ(count(db.handle(), "runs"), 1);
}
