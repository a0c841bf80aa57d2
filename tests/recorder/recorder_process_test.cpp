// The real swarm-recorder, fed by a tiny DDS publisher in this test, in a DDS domain of its own.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "swarm/dds/topics.hpp"
#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"

namespace fs = std::filesystem;
using namespace swarm;
using namespace std::chrono_literals;

namespace {

struct Recorder {
  pid_t pid = 0;
  std::string dir;
  Recorder(const std::string& dir_, int domain) : dir(dir_) {
    const std::vector<std::string> argv = {std::string(SWARM_BIN_DIR) + "/swarm-recorder",
                                           "--run-dir",
                                           dir,
                                           "--domain",
                                           std::to_string(domain),
                                           "--scenario",
                                           std::string(SWARM_SOURCE_DIR) + "/scenarios/bowl.yaml",
                                           "--command-line",
                                           "recorder_process_test",
                                           "--batch-ms",
                                           "20"};
    pid = ::fork();
    if (pid == 0) {
      std::vector<char*> a;
      for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
      a.push_back(nullptr);
      ::execv(a[0], a.data());
      ::_exit(127);
    }
  }
  ~Recorder() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
  bool wait_ready(std::chrono::seconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (fs::exists(dir + "/recorder.ready")) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  // Signals and waits; returns the wait status (or -1 on timeout).
  int stop(int sig, std::chrono::seconds timeout) {
    ::kill(pid, sig);
    const auto end = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (std::chrono::steady_clock::now() < end) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        pid = 0;
        return status;
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }
};

std::string fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("swarm-recorder-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

// The writer has matched the recorder's reader. Discovery is not symmetric: the reader side may
// match the writer a moment later, and a sample sent in between reaches it only through the
// writer's history (transient-local, KEEP_LAST 8 for poses; docs/RECORDING.md, "Start-up"). A test
// that writes more samples than that first writes one and waits until it is acknowledged
// (first_acked): then the reader has matched too.
template <typename M>
void wait_matched(dds::Writer<M>& w) {
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (w.matched_readers() == 0 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(5ms);
  ASSERT_GT(w.matched_readers(), 0u) << "the recorder's reader never matched";
}

template <typename M>
void first_acked(dds::Writer<M>& w, const M& first) {
  w.write(first);
  ASSERT_EQ(dds_wait_for_acks(w.get(), DDS_SECS(10)), DDS_RETCODE_OK)
      << "the recorder never acknowledged the first sample";
}

// A participant that speaks for `identity` (the recorder's ingress check accepts a sample by
// the identity of its writer, docs/SECURITY.md).
dds::ParticipantOptions as(const std::string& identity) {
  dds::ParticipantOptions po;
  po.identity = identity;
  return po;
}

// Every sample these writers wrote has reached the recorder (its reader acknowledged them), so
// the recorder holds them before it is told to stop.
void wait_acked(std::initializer_list<dds_entity_t> writers) {
  for (const dds_entity_t w : writers) ASSERT_EQ(dds_wait_for_acks(w, DDS_SECS(10)), DDS_RETCODE_OK);
}

msg::Pose pose(msg::Step k) {
  msg::Pose p;
  p.agent_id = 0;
  p.step = k;
  p.position = Vec3(0.1 * k, 0.0, 0.0);
  return p;
}

}  // namespace

// Each test: a recorder of its own in a DDS domain of its own, ready, writing into a fresh folder.
class RecorderProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    dds::set_default_domain(static_cast<dds_domainid_t>(lease.domain()));
    dir = fresh_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    rec.emplace(dir, lease.domain());
    ASSERT_TRUE(rec->wait_ready(20s));
  }
  runtime::DomainLease lease;
  std::string dir;
  std::optional<Recorder> rec;
};

TEST_F(RecorderProcess, RecordsEverySamplePublishedAndSaysItRecordedEverything) {
  {
    dds::Participant p(as("agent-0"));
    dds::Writer<msg::Pose> poses(p);
    dds::Writer<msg::Measurement> measurements(p);
    dds::Writer<msg::Event> events(p);
    dds::Writer<msg::PublisherReport> report(p);
    wait_matched(poses);
    wait_matched(measurements);
    wait_matched(events);
    wait_matched(report);
    // 300 of each, more than the topics' depths: the first of each acknowledged before the rest.
    first_acked(poses, pose(0));
    first_acked(measurements, msg::Measurement{});
    for (msg::Step k = 1; k < 300; ++k) {
      poses.write(pose(k));
      msg::Measurement m;
      m.step = k;
      measurements.write(m);
    }
    events.write(msg::Event{1, 1, 299, 0.0, "agent", "agent_stopped", 0, R"({"agent":0})"});
    report.write(
        msg::PublisherReport{"agent-0",
                             static_cast<std::uint32_t>(::getpid()),
                             {{"swarm/pose", 300, 0, 0}, {"swarm/measurement", 300, 0, 0}, {"swarm/event", 1, 0, 0}}});
    wait_acked({poses.get(), measurements.get(), events.get(), report.get()});
  }
  const int status = rec->stop(SIGTERM, 20s);
  ASSERT_NE(status, -1) << "the recorder did not stop on SIGTERM";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::ifstream f(dir + "/recorder.report.json");
  const auto rep = nlohmann::json::parse(f);
  EXPECT_TRUE(rep["completeness"]["recorded_everything"].get<bool>()) << rep["completeness"].dump(2);
  EXPECT_EQ(rep["by_writer"]["swarm/pose"]["agent-0"], 300);
  recorder::RunDatabase db(dir + "/run.db");
  EXPECT_EQ(recorder::scalar(db.handle(), "SELECT count(*) FROM poses"), 300);
  EXPECT_EQ(recorder::scalar(db.handle(), "SELECT count(*) FROM completeness WHERE status = 'complete'"), 3);
  EXPECT_EQ(recorder::scalar(db.handle(), "SELECT seed FROM runs"), 7);  // bowl.yaml's
  EXPECT_EQ(recorder::scalar(db.handle(), "SELECT count(*) FROM runs WHERE ended_wall_s > started_wall_s"), 1);
  fs::remove_all(dir);
}

// recorder.seen.json is what the world's start-up gate reads: whose poses and clock samples the
// recorder has, which agents it has a reading for (each in its own partition, its own writer), and
// whose measurement and group-message writers it has matched (the volatile topics: before any
// sample is written).
TEST_F(RecorderProcess, SeenFileNamesThePosesClockPerAgentReadingsAndMatchedVolatileWritersItHas) {
  nlohmann::json seen;
  {
    dds::Participant agent(as("agent-0")), world(as("field_service"));
    dds::Writer<msg::Pose> poses(agent);
    dds::Writer<msg::Clock> clock(world);
    dds::Writer<msg::Reading> reading_2(world, dds::agent_partition(2));
    dds::Writer<msg::Measurement> measurements(agent);     // writes nothing
    dds::Writer<msg::GroupMessage> group_messages(agent);  // writes nothing
    wait_matched(poses);
    wait_matched(clock);
    wait_matched(reading_2);
    poses.write(pose(0));
    clock.write(msg::Clock{});
    msg::Reading r;
    r.agent_id = 2;
    reading_2.write(r);
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < end) {
      std::ifstream f(dir + "/recorder.seen.json");
      seen = f ? nlohmann::json::parse(f, nullptr, false) : nlohmann::json();
      if (seen.is_object() && seen.value("readings_for", nlohmann::json::array()).size() == 1 &&
          seen.value("clock_from", nlohmann::json::array()).size() == 1 &&
          seen.value("poses_from", nlohmann::json::array()).size() == 1 &&
          seen.value("measurement_writers_from", nlohmann::json::array()).size() == 1 &&
          seen.value("group_writers_from", nlohmann::json::array()).size() == 1)
        break;
      std::this_thread::sleep_for(20ms);
    }
  }
  ASSERT_TRUE(seen.is_object());
  EXPECT_EQ(seen["readings_for"], nlohmann::json::array({2})) << seen.dump();
  EXPECT_EQ(seen["clock_from"], nlohmann::json::array({"field_service"})) << seen.dump();
  EXPECT_EQ(seen["poses_from"], nlohmann::json::array({"agent-0"})) << seen.dump();
  EXPECT_EQ(seen["measurement_writers_from"], nlohmann::json::array({"agent-0"})) << seen.dump();
  EXPECT_EQ(seen["group_writers_from"], nlohmann::json::array({"agent-0"})) << seen.dump();
  EXPECT_NE(rec->stop(SIGTERM, 20s), -1) << "the recorder did not stop on SIGTERM";
  fs::remove_all(dir);
}

TEST_F(RecorderProcess, KilledWithSigkillMidRunLeavesAReadableDatabase) {
  dds::Participant p(as("agent-0"));
  dds::Writer<msg::Pose> poses(p);
  wait_matched(poses);
  // Publish until the recorder has committed poses to run.db (a batch every 20 ms), and a few
  // hundred more, then kill it while samples are still arriving.
  msg::Step k = 0;
  const auto committed = [&] {
    try {
      recorder::RunDatabase db(dir + "/run.db", recorder::RunDatabase::Mode::ReadOnly);
      return recorder::scalar(db.handle(), "SELECT count(*) FROM poses") > 0;
    } catch (const std::exception&) {
      return false;  // not created yet, or its schema not committed yet
    }
  };
  bool stored = false;
  for (const auto end = std::chrono::steady_clock::now() + 30s; !stored && std::chrono::steady_clock::now() < end;) {
    for (int i = 0; i < 50; ++i) poses.write(pose(k++));
    std::this_thread::sleep_for(2ms);  // (pacing, so that the writer's history does not block it)
    stored = committed();
  }
  ASSERT_TRUE(stored) << "the recorder committed no pose of " << k << " in 30 s";
  for (int i = 0; i < 300; ++i) poses.write(pose(k++));
  const int status = rec->stop(SIGKILL, 10s);
  ASSERT_NE(status, -1);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(dir + "/recorder.report.json"));
  recorder::RunDatabase db(dir + "/run.db", recorder::RunDatabase::Mode::Open);
  recorder::Query ic(db.handle(), "PRAGMA integrity_check");
  ASSERT_TRUE(ic.next());
  EXPECT_EQ(ic.s(0), "ok");
  const auto n = recorder::scalar(db.handle(), "SELECT count(*) FROM poses");
  EXPECT_GT(n, 0);
  EXPECT_LE(n, static_cast<std::int64_t>(k));
  // Whole rows of what was published, each once.
  EXPECT_LT(recorder::scalar(db.handle(), "SELECT max(step) FROM poses"), static_cast<std::int64_t>(k));
  EXPECT_EQ(recorder::scalar(db.handle(), "SELECT count(DISTINCT step) FROM poses"), n);
  EXPECT_EQ(recorder::scalar(db.handle(), "SELECT count(*) FROM runs"), 1);
  fs::remove_all(dir);
}

// The validated wire (docs/SECURITY.md): a writer that announced no identity and a phantom agent
// (id 7 in a run of 3) are rejected by the recorder itself, counted by writer and reason in its
// report, and recorded as `sample_rejected` events; the legitimate pose beside them is stored.
TEST_F(RecorderProcess, RejectsAndCountsAnOutsidersSamplesAndAPhantomAgentAndStoresOnlyTheRealPose) {
  {
    dds::Participant rogue, phantom(as("agent-7")), agent(as("agent-0"));
    dds::Writer<msg::Pose> forged(rogue), ghost(phantom), real(agent);
    dds::Writer<msg::Clock> forged_clock(rogue);
    wait_matched(forged);
    wait_matched(ghost);
    wait_matched(real);
    wait_matched(forged_clock);
    for (msg::Step k = 0; k < 5; ++k) forged.write(pose(k));
    msg::Clock stop;
    stop.stop = true;
    stop.reason = "converged";
    forged_clock.write(stop);
    msg::Pose p7 = pose(0);
    p7.agent_id = 7;
    ghost.write(p7);
    real.write(pose(0));
    wait_acked({forged.get(), ghost.get(), real.get(), forged_clock.get()});
  }
  ASSERT_NE(rec->stop(SIGTERM, 20s), -1) << "the recorder did not stop on SIGTERM";
  std::ifstream f(dir + "/recorder.report.json");
  const auto rep = nlohmann::json::parse(f);
  std::map<std::string, std::uint64_t> rejected;  // "topic writer reason" -> count
  for (const auto& r : rep["rejected"])
    rejected[r["topic"].get<std::string>() + " " + r["writer"].get<std::string>() + " " +
             r["reason"].get<std::string>()] += r["count"].get<std::uint64_t>();
  // Its samples, and the dispose of its instances when its writers go (autodispose) if that
  // arrives while they are still known: 5 or 6 poses, 1 or 2 clocks.
  EXPECT_GE(rejected["swarm/pose  outsider"], 5u) << rep["rejected"].dump();
  EXPECT_LE(rejected["swarm/pose  outsider"], 6u) << rep["rejected"].dump();
  EXPECT_GE(rejected["swarm/clock  outsider"], 1u) << rep["rejected"].dump();
  EXPECT_LE(rejected["swarm/clock  outsider"], 2u) << rep["rejected"].dump();
  EXPECT_EQ(rejected["swarm/pose agent-7 agent_out_of_range"], 1u) << rep["rejected"].dump();
  recorder::RunDatabase db(dir + "/run.db");
  EXPECT_EQ(recorder::scalar(db.handle(), "SELECT count(*) FROM poses"), 1);
  EXPECT_EQ(recorder::scalar(db.handle(), "SELECT count(*) FROM clock"), 0);
  // One event per (writer, reason): the outsider's (pose and clock together) and agent-7's.
  EXPECT_EQ(recorder::scalar(db.handle(),
                             "SELECT count(*) FROM events WHERE kind = 'sample_rejected' AND writer = 'recorder'"),
            2);
  fs::remove_all(dir);
}
