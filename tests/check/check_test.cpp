// swarm check over seeded databases: a clean run passes; each bad one is caught, by kind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>

#include <sqlite3.h>
#include "swarm/check/check.hpp"

#include "swarm/recorder/run_database.hpp"

namespace fs = std::filesystem;
using namespace swarm;
using recorder::RunDatabase;

namespace {

msg::Pose pose(msg::AgentId a, msg::Step k, std::uint32_t inc = 0) {
  msg::Pose p;
  p.agent_id = a;
  p.incarnation = inc;
  p.step = k;
  return p;
}
msg::Reading reading(msg::AgentId a, msg::Step k, msg::Step deliver, double taken = 10.0, double delivered = 10.01) {
  msg::Reading r;
  r.agent_id = a;
  r.step = k;
  r.deliver_step = deliver;
  r.taken_time_s = taken;
  r.delivered_time_s = delivered;
  return r;
}
msg::GroupState group(msg::GroupId g, std::uint32_t epoch, std::vector<msg::AgentId> members, msg::Step step,
                      std::uint32_t n_min = 3, bool dissolved = false, std::string change = "formed",
                      std::string reason = "") {
  msg::GroupState s;
  s.group_id = g;
  s.epoch = epoch;
  s.members = std::move(members);
  s.estimator_id = s.members.empty() ? 0 : s.members.front();
  s.n_min = n_min;
  s.step = step;
  s.dissolved = dissolved;
  s.change = std::move(change);
  s.reason = std::move(reason);
  return s;
}

// A small clean run: 3 agents, 20 steps, a group of 3 from step 5 to 15, a planned kill with its event.
void clean_run(RunDatabase& db) {
  db.begin_run({"seeded", "", 1, "", "", "", 0.0});
  for (msg::Step k = 0; k < 20; ++k)
    for (msg::AgentId a = 0; a < 3; ++a) {
      db.add(pose(a, k));
      db.add(reading(a, k, k + 1));
    }
  db.add(group(1, 1, {0, 1, 2}, 5));
  db.add(group(1, 2, {}, 15, 3, true, "dissolved", "switch back"));
  db.add_planned_fault(8, "kill", "agent-2");
  db.add(msg::Event{0, 1, 8, 0.0, "launcher", "fault_injected", 0, R"({"fault":"kill","target":"agent-2"})"});
}

struct Seeded {
  fs::path dir;
  std::vector<check::Violation> v;
  explicit Seeded(const std::function<void(RunDatabase&)>& extra) {
    dir = fs::temp_directory_path() / ("swarm-check-test-" + std::to_string(::getpid()) + "-" +
                                       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(dir);
    {
      RunDatabase db((dir / "run.db").string(), RunDatabase::Mode::Create, {});
      clean_run(db);
      extra(db);
    }
    v = check::check_run(dir.string());
  }
  ~Seeded() { fs::remove_all(dir); }
  std::size_t of(const std::string& kind) const {
    return static_cast<std::size_t>(std::count_if(v.begin(), v.end(), [&](const auto& x) { return x.kind == kind; }));
  }
};

}  // namespace

TEST(Check, ACleanRunHasNoViolations) {
  Seeded s([](RunDatabase&) {});
  EXPECT_TRUE(s.v.empty()) << s.v.front().message;
  EXPECT_EQ(check::to_json(s.v)["violations"], 0);
}

TEST(Check, CatchesAnAgentInTwoGroupsAtOnce) {
  Seeded s([](RunDatabase& db) { db.add(group(2, 1, {2, 3, 4}, 7)); });
  ASSERT_EQ(s.of("agent_in_two_groups"), 1u);
  EXPECT_NE(s.v[0].message.find("agent 2 is a member of groups 1 and 2 at step 7"), std::string::npos)
      << s.v[0].message;
}

TEST(Check, AMergeAnnouncedInOneStepIsNotTwoGroups) {
  Seeded s([](RunDatabase& db) {
    db.add(group(3, 1, {5, 6, 7}, 6));
    db.add(group(1, 3, {0, 1, 2, 5, 6, 7}, 9, 3, false, "merged"));
    db.add(group(3, 2, {}, 9, 3, true, "merged", "into group 1"));
  });
  EXPECT_EQ(s.of("agent_in_two_groups"), 0u);
}

TEST(Check, CatchesAGroupBelowItsMinimumWithoutAnEventSayingWhy) {
  Seeded s([](RunDatabase& db) { db.add(group(1, 2, {0, 1}, 10, 3, false, "", "")); });
  ASSERT_EQ(s.of("group_below_min"), 1u);
  EXPECT_NE(s.v[0].message.find("group 1 has 2 members {0,1} < N_min 3 at step 10"), std::string::npos);
}

TEST(Check, AGroupBelowItsMinimumIsFineWhenAnEventSaysWhy) {
  Seeded lost([](RunDatabase& db) {
    db.add(msg::Event{3, 1, 9, 0.0, "field_service", "agent_lost", 1, R"({"agent":2})"});
    db.add(group(1, 2, {0, 1}, 10, 3, false, "", ""));
  });
  EXPECT_EQ(lost.of("group_below_min"), 0u);
  Seeded named([](RunDatabase& db) {
    db.add(msg::Event{1, 1, 10, 0.0, "agent", "group_below_min", 1, R"({"group":1})"});
    db.add(group(1, 2, {0, 1}, 10, 3, false, "", ""));
  });
  EXPECT_EQ(named.of("group_below_min"), 0u);
  Seeded announced([](RunDatabase& db) {
    db.add(group(1, 2, {0, 1}, 10, 3, false, "continued", "2 >= observable minimum"));
  });
  EXPECT_EQ(announced.of("group_below_min"), 0u);
}

TEST(Check, CatchesAReadingDeliveredBeforeItWasTaken) {
  Seeded s([](RunDatabase& db) {
    db.add(reading(1, 12, 11));              // deliverable a step before it was taken
    db.add(reading(2, 13, 14, 20.0, 19.5));  // sent half a second before it was taken
  });
  EXPECT_EQ(s.of("reading_before_taken"), 2u);
}

TEST(Check, CatchesStepsGoingBackWithinAnIncarnationButNotAcrossIncarnations) {
  Seeded s([](RunDatabase& db) {
    db.add(pose(0, 4));     // agent 0 went back from 19 to 4
    db.add(pose(1, 0, 1));  // agent 1 restarted: incarnation 1 starts again at 0
    db.add(pose(1, 1, 1));
  });
  ASSERT_EQ(s.of("step_not_monotonic"), 1u);
  EXPECT_NE(s.v[0].message.find("agent 0 (incarnation 0): step went back from 19 to 4"), std::string::npos);
}

TEST(Check, CatchesAPlannedFaultWithoutAnEvent) {
  Seeded s([](RunDatabase& db) {
    db.add_planned_fault(12, "pause", "field_service");
    db.add_planned_fault(14, "kill", "agent-1");
    db.add(msg::Event{0, 2, 14, 0.0, "launcher", "fault_injected", 0, R"({"fault":"kill","target":"agent-1"})"});
  });
  ASSERT_EQ(s.of("fault_without_event"), 1u);
  EXPECT_NE(s.v[0].message.find("fault pause on field_service planned at step 12"), std::string::npos);
}

TEST(Check, EveryKindIsCountedInTheJson) {
  Seeded s([](RunDatabase& db) {
    db.add(group(2, 1, {2, 3, 4}, 7));
    db.add(reading(1, 12, 11));
    db.add(pose(0, 4));
    db.add_planned_fault(12, "pause", "field_service");
    db.add(group(1, 2, {0, 1}, 16, 3, false, "", ""));
  });
  const auto j = check::to_json(s.v);
  for (const auto& k : check::violation_kinds()) EXPECT_GE(j["by_kind"][k].get<int>(), 1) << k;
}

// ---- what the database lets the check judge -----------------------------------------------------

namespace {
struct SeededFile {
  fs::path dir;
  explicit SeededFile(bool finished) {
    dir = fs::temp_directory_path() / ("swarm-check-judge-" + std::to_string(::getpid()) + "-" +
                                       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(dir);
    RunDatabase db((dir / "run.db").string(), RunDatabase::Mode::Create, {});
    clean_run(db);
    if (finished) db.end_run(1.0, "done");
  }
  ~SeededFile() { fs::remove_all(dir); }
  void sql(const std::string& s) const {
    RunDatabase db((dir / "run.db").string(), RunDatabase::Mode::Open);
    ASSERT_EQ(sqlite3_exec(db.handle(), s.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  }
};
}  // namespace

TEST(Check, AFinishedRunIsJudgedWhole) {
  SeededFile f(true);
  const auto j = check::judge_run(f.dir.string());
  EXPECT_TRUE(j.violations.empty());
  EXPECT_TRUE(j.integrity.finished);
  EXPECT_TRUE(check::to_json(j)["database"]["problems"].empty());
}

TEST(Check, ARunWithoutItsEndMarkerIsJudgedAsIncomplete) {
  SeededFile f(false);
  const auto j = check::judge_run(f.dir.string());
  EXPECT_TRUE(j.violations.empty());
  EXPECT_FALSE(j.integrity.finished);
  EXPECT_EQ(j.integrity.last_step, 19);
  EXPECT_FALSE(check::to_json(j)["database"]["finished"].get<bool>());
}

TEST(Check, GroupMembersThatDoNotParseCannotBeJudged) {
  SeededFile f(true);
  f.sql("UPDATE group_states SET members = '[0,1' WHERE epoch = 1");
  try {
    (void)check::judge_run(f.dir.string());
    FAIL() << "judged a run whose group members do not parse";
  } catch (const recorder::DatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be judged"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("group_states.members"), std::string::npos) << e.what();
  }
}

TEST(Check, ADatabaseOfANewerSchemaCannotBeJudged) {
  SeededFile f(true);
  f.sql("PRAGMA user_version = 99");
  EXPECT_THROW((void)check::judge_run(f.dir.string()), recorder::DatabaseError);
}
