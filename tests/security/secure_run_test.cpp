// `swarm run --secure` end to end: real processes with DDS Security on loopback, and probes
// (secure_probe, a process of their own) that try to join or forge.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "../integration/swarm_process.hpp"
#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kShippedConfig = "file://" + std::string(SWARM_SOURCE_DIR) + "/deploy/cyclonedds.xml";

// A bowl run that goes on long enough for the probes (it never gets within 0.01 of the source).
std::string long_bowl(const std::string& dir, int max_steps) {
  return write_scenario(dir, "bowl-long",
                        "name: bowl-long\nseed: 7\nfield: {kind: bowl, center: [10, 10], weights: [1, 2]}\n"
                        "noise: {kind: relative, percent: 3, distribution: uniform}\nlatency: {kind: constant, ms: 2}\n"
                        "agents: {count: 3, region: {min: [0, 0], max: [2, 2]}, max_step: 0.6}\n"
                        "strategy: {type: gradient, step: 0.5, perturbation: 0.05}\n"
                        "clock: {mode: lockstep, dt: 0.1, step_timeout_s: 5}\n"
                        "stop: {max_steps: " +
                            std::to_string(max_steps) + ", distance_tolerance: 0.01, require: any}\n");
}

struct LiveRun {
  Child child;
  std::string dir;
  int domain = 0;
};

LiveRun start_run(const std::string& scenario, const std::string& dir, int domain,
                  const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {
      bin("swarm"), "run", scenario, "--json", "--quiet", "--out", dir, "--domain", std::to_string(domain)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return {Child::start(argv, dir + ".stdout"), dir, domain};
}

// Waits (at most `limit`) until `ready` holds; false on timeout.
template <class F>
bool wait_for(F ready, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!ready()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// The recorder has stored poses of every one of the run's `n` agents (RUN/recorder.seen.json).
bool recorder_has_poses_of(const std::string& dir, std::size_t n) {
  std::ifstream f(dir + "/recorder.seen.json");
  if (!f) return false;
  const json j = json::parse(f, nullptr, false);
  return !j.is_discarded() && j.contains("poses_from") && j["poses_from"].size() >= n;
}

json last_json_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line[0] == '{') last = line;
  return last.empty() ? json(nullptr) : json::parse(last, nullptr, false);
}

// SELECT count(*) ... from a run database.
// One number from the run's database (recorder::scalar over a read-only RunDatabase).
std::int64_t count(const std::string& db_path, const std::string& sql) {
  recorder::RunDatabase db(db_path, recorder::RunDatabase::Mode::ReadOnly);
  return recorder::scalar(db.handle(), sql);
}

// Every pose of a run database, "agent step x y" a line, in order.
std::string poses_of(const std::string& db_path) {
  recorder::RunDatabase db(db_path, recorder::RunDatabase::Mode::ReadOnly);
  recorder::Query q(db.handle(), "SELECT agent_id, step, x, y FROM poses ORDER BY agent_id, step");
  std::ostringstream out;
  out.precision(17);
  while (q.next()) out << q.i(0) << ' ' << q.i(1) << ' ' << q.d(2) << ' ' << q.d(3) << '\n';
  return out.str();
}

void expect_nothing_left(const std::string& dir) {
  EXPECT_TRUE(wait_for([&] { return processes_mentioning(dir).empty(); }, 10s))
      << "processes of " << dir << " left running";
}

}  // namespace

TEST(SecureRun, AParticipantWithoutCredentialsMatchesNoEndpointOfASecureRun) {
  const std::string dir = fresh_dir("secure-outsider");
  const runtime::DomainLease domain;
  LiveRun run = start_run(long_bowl(dir + "-sc", 400), dir, domain.domain(), {"--secure"});
  // The outsider listens and writes for as long as the run lasts.
  Child outsider = Child::start({bin("secure_probe"), "outsider", "--domain", std::to_string(domain.domain()),
                                 "--dds-config", kShippedConfig, "--until", dir + "/summary.json", "--timeout", "60"},
                                dir + "-outsider.stdout");
  ASSERT_TRUE(wait_for([&] { return recorder_has_poses_of(dir, 3); }, 60s)) << "the secure run never got going";
  const int rc = run.child.wait(120s);
  EXPECT_EQ(outsider.wait(30s), 0) << outsider.output();
  const json o = last_json_line(outsider.output());
  ASSERT_TRUE(o.is_object()) << outsider.output();
  EXPECT_EQ(o["matched_writers"], 0) << o;
  EXPECT_EQ(o["matched_readers"], 0) << o;
  EXPECT_EQ(o["samples"], 0) << o;
  EXPECT_GT(o["written"].get<int>(), 0) << o;
  EXPECT_EQ(rc, 1) << run.child.output();  // max_steps, not converged: the run itself went its way
  EXPECT_EQ(count(dir + "/run.db", "SELECT count(*) FROM poses WHERE x > 100"), 0);
  const json summary = read_json(dir + "/summary.json");
  EXPECT_EQ(summary["security"]["mode"], "secure");
  EXPECT_EQ(summary["steps"], 400);
  expect_nothing_left(dir);
}

TEST(SecureRun, AgentOnesCredentialsCannotPublishAgentZerosPose) {
  const std::string dir = fresh_dir("secure-forge");
  const runtime::DomainLease domain;
  LiveRun run = start_run(long_bowl(dir + "-sc", 300), dir, domain.domain(), {"--secure"});
  ASSERT_TRUE(wait_for([&] { return fs::exists(dir + "/security/agent-1.xml"); }, 30s));
  Child forger = Child::start({bin("secure_probe"), "forge", "--domain", std::to_string(domain.domain()),
                               "--dds-config", kShippedConfig + ",file://" + dir + "/security/agent-1.xml",
                               "--identity", "agent-1", "--until", dir + "/summary.json", "--timeout", "60"},
                              dir + "-forge.stdout");
  const int rc = run.child.wait(120s);
  ASSERT_EQ(forger.wait(30s), 0) << forger.output();
  const json f = last_json_line(forger.output());
  ASSERT_TRUE(f.is_object()) << forger.output();
  // Its own plugin refuses a writer in agent 0's partition ...
  EXPECT_EQ(f["foreign_partition_writer"], "refused") << f;
  // ... and what it writes from its own partition, naming agent 0, matched the run's readers but
  // reached none: not the recorder, not the world (the run still ran its 300 steps).
  EXPECT_GT(f["matched_readers"].get<int>(), 0) << f;
  EXPECT_GT(f["written"].get<int>(), 50) << f;
  EXPECT_EQ(count(dir + "/run.db", "SELECT count(*) FROM poses WHERE x > 100"), 0);
  EXPECT_GT(count(dir + "/run.db", "SELECT count(*) FROM poses WHERE agent_id = 0"), 0);
  EXPECT_EQ(rc, 1) << run.child.output();
  EXPECT_EQ(read_json(dir + "/summary.json")["steps"], 300);
  const json rec = read_json(dir + "/recorder.report.json");
  // The recorder rejected them by the ingress check: agent 0's pose from agent 1's partition.
  std::uint64_t forged = 0;
  for (const auto& r : rec["rejected"])
    if (r["topic"] == "swarm/pose" && r["writer"] == "agent-1") forged += r["count"].get<std::uint64_t>();
  EXPECT_GT(forged, 0u) << rec.dump();
  expect_nothing_left(dir);
}

TEST(SecureRun, GivesTheSameTrajectoriesAsThePlainRunOfTheSameSeed) {
  const std::string plain = fresh_dir("secure-same-plain"), secure = fresh_dir("secure-same-secure");
  int rc_plain = 0, rc_secure = 0;
  {
    const runtime::DomainLease d;
    LiveRun r = start_run(scenario_path("bowl"), plain, d.domain(), {});
    rc_plain = r.child.wait(120s);
  }
  {
    const runtime::DomainLease d;
    LiveRun r = start_run(scenario_path("bowl"), secure, d.domain(), {"--secure"});
    rc_secure = r.child.wait(120s);
  }
  EXPECT_EQ(rc_plain, 0) << read_json(plain + "/summary.json").dump();
  EXPECT_EQ(rc_secure, 0) << read_json(secure + "/summary.json").dump();
  const std::string a = poses_of(plain + "/run.db"), b = poses_of(secure + "/run.db");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_EQ(read_json(plain + "/summary.json")["steps"], read_json(secure + "/summary.json")["steps"]);
  // Plain mode has no credentials; secure mode's keys are the owner's alone.
  EXPECT_FALSE(fs::exists(plain + "/security"));
  struct stat st {};
  ASSERT_EQ(::stat((secure + "/security").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  for (const auto& e : fs::directory_iterator(secure + "/security")) {
    ASSERT_EQ(::stat(e.path().c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u) << e.path();
  }
  expect_nothing_left(plain);
  expect_nothing_left(secure);
}

TEST(SecureRun, ARunFolderWhereKeysCannotBeWrittenIsRefusedBeforeAnythingStarts) {
  const std::string dir = fresh_dir("secure-unwritable");
  fs::create_directories(dir);
  std::ofstream(dir + "/security") << "a file where the credentials' folder would go\n";
  const runtime::DomainLease d;
  LiveRun r = start_run(scenario_path("bowl"), dir, d.domain(), {"--secure"});
  const int rc = r.child.wait(60s);
  EXPECT_TRUE(rc == 1 || rc == 2) << rc;
  const json out = json::parse(r.child.output(), nullptr, false);
  ASSERT_TRUE(out.is_object()) << r.child.output();
  EXPECT_NE(out.dump().find("secure mode: cannot create " + dir + "/security"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/run.db"));
  expect_nothing_left(dir);
}
