// recorder::inspect on crafted run databases: what a reader may conclude before judging a run.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>

#include "swarm/recorder/integrity.hpp"
#include "swarm/recorder/run_database.hpp"

namespace fs = std::filesystem;
using namespace swarm;
using recorder::RunDatabase;

namespace {

struct TempDb {
  fs::path dir;
  TempDb() {
    dir = fs::temp_directory_path() / ("swarm-integrity-test-" + std::to_string(::getpid()) + "-" +
                                       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(dir);
  }
  ~TempDb() { fs::remove_all(dir); }
  std::string path() const { return (dir / "run.db").string(); }
};

// A small run of `agents` x `steps` poses with a group and an estimate; `finished` writes the
// end-of-run marker.
void record(const std::string& path, bool finished, int agents = 3, int steps = 20) {
  RunDatabase db(path, RunDatabase::Mode::Create, {});
  db.begin_run({"bowl", "name: bowl\n", 1, "swarm run bowl", "", "", 0.0});
  for (int k = 0; k < steps; ++k)
    for (int a = 0; a < agents; ++a) {
      msg::Pose p;
      p.agent_id = static_cast<msg::AgentId>(a);
      p.step = static_cast<msg::Step>(k);
      db.add(p);
    }
  msg::GroupState gs;
  gs.group_id = 1;
  gs.members = {0, 1, 2};
  gs.step = 5;
  db.add(gs);
  msg::GroupEstimate ge;
  ge.group_id = 1;
  ge.state = {1, 2, 3};
  ge.covariance = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  db.add(ge);
  db.add(msg::Event{0, 1, 3, 0.3, "field_service", "world_started", 0, "{}"});
  if (finished) db.end_run(1.0, "done");
}

// Runs `sql` on the file directly, as a damaged or hand-edited database would be.
void edit(const std::string& path, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &h), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(h);
}

recorder::Integrity inspect(const std::string& path) {
  RunDatabase db(path, RunDatabase::Mode::ReadOnly);
  return recorder::inspect(db.handle());
}

std::string all(const recorder::Integrity& i) {
  std::string s;
  for (const auto& p : i.problems) s += p + "\n";
  return s;
}

}  // namespace

TEST(Integrity, AFinishedRunHasNoProblems) {
  TempDb t;
  record(t.path(), true);
  const auto i = inspect(t.path());
  EXPECT_TRUE(i.readable);
  EXPECT_TRUE(i.finished);
  EXPECT_EQ(i.last_step, 19);
  EXPECT_TRUE(i.problems.empty()) << all(i);
}

TEST(Integrity, ARunWithoutItsEndMarkerIsIncompleteAndSaysWhereItsDataEnds) {
  TempDb t;
  record(t.path(), false);
  const auto i = inspect(t.path());
  EXPECT_TRUE(i.readable);
  EXPECT_FALSE(i.finished);
  ASSERT_EQ(i.problems.size(), 1u);
  EXPECT_NE(i.problems[0].find("no end-of-run marker"), std::string::npos) << all(i);
  EXPECT_NE(i.problems[0].find("ends at step 19"), std::string::npos) << all(i);
}

TEST(Integrity, ANewerSchemaIsRefusedWhenOpened) {
  TempDb t;
  record(t.path(), true);
  edit(t.path(), "PRAGMA user_version = 99");
  try {
    RunDatabase db(t.path(), RunDatabase::Mode::ReadOnly);
    FAIL() << "opened a database of schema 99";
  } catch (const recorder::DatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 99 is newer than this swarm's (1)"), std::string::npos)
        << e.what();
  }
}

TEST(Integrity, ANewerSchemaIsUnreadableToInspect) {
  TempDb t;
  record(t.path(), true);
  edit(t.path(), "PRAGMA user_version = 99");
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(t.path().c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  const auto i = recorder::inspect(h);
  sqlite3_close(h);
  EXPECT_FALSE(i.readable);
  EXPECT_NE(all(i).find("schema version 99"), std::string::npos) << all(i);
}

TEST(Integrity, AnEmptiedRunsTableIsUnreadable) {
  TempDb t;
  record(t.path(), true);
  edit(t.path(), "DELETE FROM runs");
  const auto i = inspect(t.path());
  EXPECT_FALSE(i.readable);
  EXPECT_NE(all(i).find("the runs table is empty"), std::string::npos) << all(i);
}

TEST(Integrity, MembersThatDoNotParseAreUnreadableAndNamed) {
  TempDb t;
  record(t.path(), true);
  edit(t.path(), "UPDATE group_states SET members = '[0, 1,'");
  const auto i = inspect(t.path());
  EXPECT_FALSE(i.readable);
  EXPECT_NE(all(i).find("1 rows of group_states.members do not parse as a JSON array"), std::string::npos) << all(i);
}

TEST(Integrity, MembersThatAreJsonButNotAListAreUnreadable) {
  TempDb t;
  record(t.path(), true);
  edit(t.path(), "UPDATE group_states SET members = '{\"a\": 1}'");
  EXPECT_FALSE(inspect(t.path()).readable);
}

TEST(Integrity, ACovarianceThatDoesNotParseIsUnreadableAndNamed) {
  TempDb t;
  record(t.path(), true);
  edit(t.path(), "UPDATE estimates SET covariance = 'not json'");
  const auto i = inspect(t.path());
  EXPECT_FALSE(i.readable);
  EXPECT_NE(all(i).find("estimates.covariance"), std::string::npos) << all(i);
}

TEST(Integrity, AnEventDetailThatDoesNotParseIsAWarningOnly) {
  TempDb t;
  record(t.path(), true);
  edit(t.path(), "UPDATE events SET detail = '{oops'");
  const auto i = inspect(t.path());
  EXPECT_TRUE(i.readable);
  EXPECT_TRUE(i.finished);
  EXPECT_NE(all(i).find("events.detail"), std::string::npos) << all(i);
}

TEST(Integrity, ATruncatedFileIsCalledDamagedOrTruncated) {
  TempDb t;
  record(t.path(), true, 16, 2000);  // a few MB: most pages are the poses' and their indexes'
  const auto size = fs::file_size(t.path());
  ASSERT_GT(size, 200000u);
  fs::resize_file(t.path(), size / 2);
  std::string said;
  try {
    const auto i = inspect(t.path());
    EXPECT_FALSE(i.readable);
    said = all(i);
  } catch (const recorder::DatabaseError& e) {  // cut inside the schema's pages: refused on open
    said = e.what();
  }
  EXPECT_NE(said.find("truncated"), std::string::npos) << said;
}

TEST(Integrity, AFileCutInsideItsHeaderIsNotCalledANonRunDatabase) {
  TempDb t;
  record(t.path(), true);
  fs::resize_file(t.path(), 60);
  try {
    RunDatabase db(t.path(), RunDatabase::Mode::ReadOnly);
    FAIL() << "opened a 60-byte database";
  } catch (const recorder::DatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated or damaged"), std::string::npos) << e.what();
  }
}
