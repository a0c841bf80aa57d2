// The schedule: what fires at step k / time t, once, in plan order, with follow-ups.
#include <gtest/gtest.h>

#include <limits>

#include "swarm/faults/schedule.hpp"

using namespace swarm;
using namespace swarm::faults;

namespace {
Fault at_step(Kind k, msg::Step s, const std::string& target = "agent-1") {
  Fault f;
  f.kind = k;
  f.at_step = s;
  f.target = target;
  return f;
}
std::vector<Kind> kinds(const std::vector<Firing>& v) {
  std::vector<Kind> out;
  for (const auto& x : v) out.push_back(x.fault.kind);
  return out;
}
}  // namespace

TEST(Schedule, AFaultFiresOnceAtItsStepAndNotBefore) {
  Schedule s({at_step(Kind::Kill, 10)});
  EXPECT_TRUE(s.due(9, 100.0).empty());
  const auto f = s.due(10, 100.0);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].index, 0u);
  EXPECT_TRUE(s.due(11, 101.0).empty());
  EXPECT_EQ(s.pending(), 0u);
}

TEST(Schedule, ASkippedStepStillFiresTheFault) {
  // The observer may see step 12 after step 9 (a fast swarm, a slow launcher).
  Schedule s({at_step(Kind::Kill, 10), at_step(Kind::Kill, 11, "agent-2")});
  EXPECT_EQ(s.due(12, 0.0).size(), 2u);
}

TEST(Schedule, TimeBasedFaultsFireByRunTime) {
  Fault f = at_step(Kind::Kill, 0);
  f.at_step.reset();
  f.at_time_s = 2.5;
  Schedule s({f});
  EXPECT_TRUE(s.due(1000, 2.4).empty());
  EXPECT_EQ(s.due(0, 2.5).size(), 1u);
}

TEST(Schedule, APauseQueuesItsResumeAfterTheDuration) {
  Fault p = at_step(Kind::Pause, 20, "field_service");
  p.duration_s = 2.0;
  Schedule s({p});
  const auto first = s.due(20, 10.0);
  ASSERT_EQ(kinds(first), std::vector<Kind>{Kind::Pause});
  EXPECT_EQ(s.pending(), 1u);
  EXPECT_TRUE(s.due(20, 11.9).empty());
  const auto end = s.due(20, 12.0);
  ASSERT_EQ(kinds(end), std::vector<Kind>{Kind::Resume});
  EXPECT_TRUE(end[0].fault.follow_up);
  EXPECT_EQ(end[0].origin, 0u);
  EXPECT_EQ(end[0].fault.target, "field_service");
}

TEST(Schedule, APauseWithoutDurationWaitsForAnExplicitResume) {
  Schedule s({at_step(Kind::Pause, 1)});
  EXPECT_EQ(s.due(1, 0.0).size(), 1u);
  EXPECT_EQ(s.pending(), 0u);
}

TEST(Schedule, ARestartWithNoGapStartsTheNewIncarnationInTheSameCall) {
  Fault r = at_step(Kind::Restart, 5);
  r.after_s = 0.0;
  Schedule s({r});
  const auto f = s.due(5, 1.0);
  ASSERT_EQ(kinds(f), (std::vector<Kind>{Kind::Restart, Kind::Restart}));
  EXPECT_FALSE(f[0].fault.follow_up);
  EXPECT_TRUE(f[1].fault.follow_up);
}

TEST(Schedule, AStepWindowEndsAfterItsStepsFromWhenItFired) {
  Fault d = at_step(Kind::Drop, 50, "");
  d.topic = "swarm/reading";
  d.fraction = 0.2;
  d.steps = 100;
  Schedule s({d});
  EXPECT_EQ(s.due(52, 0.0).size(), 1u);  // fired late, at 52
  EXPECT_TRUE(s.due(151, 0.0).empty());
  const auto end = s.due(152, 0.0);
  ASSERT_EQ(end.size(), 1u);
  EXPECT_TRUE(end[0].fault.follow_up);
  EXPECT_EQ(end[0].fault.kind, Kind::Drop);
}

TEST(Schedule, AddedFaultsFireAtTheNextCall) {
  Schedule s;
  Fault f = at_step(Kind::Kill, 0);
  const auto i = s.add(f);
  const auto due = s.due(7, 3.0);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].index, i);
}

TEST(Schedule, TheSamePlanGivesTheSameFiringsWhateverTheCallPattern) {
  std::vector<Fault> plan;
  for (msg::Step k = 1; k <= 40; k += 3) {
    Fault f = at_step(k % 2 ? Kind::Pause : Kind::Kill, k, "agent-" + std::to_string(k % 4));
    f.duration_s = 0.5;
    plan.push_back(f);
  }
  Schedule a(plan), b(plan);
  std::vector<std::size_t> fa, fb;
  for (msg::Step k = 0; k <= 60; ++k)
    for (const auto& x : a.due(k, 0.1 * static_cast<double>(k))) fa.push_back(x.index);
  for (msg::Step k = 0; k <= 60; k += 5)  // coarser polling
    for (const auto& x : b.due(k, 0.1 * static_cast<double>(k))) fb.push_back(x.index);
  std::sort(fa.begin(), fa.end());
  std::sort(fb.begin(), fb.end());
  EXPECT_EQ(fa, fb);
  EXPECT_EQ(a.pending(), 0u);
}

TEST(Schedule, AHeldFaultFiresOnlyAtTheTimeItIsMovedTo) {
  Fault f = at_step(Kind::Pause, 0);
  f.at_step.reset();
  f.at_time_s = 1.0;  // 1 s after the world's step 1, which is not known yet
  f.duration_s = 2.0;
  Schedule s({f});
  s.set_time(0, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(s.due(0, 50.0).empty());
  s.set_time(0, 7.5 + 1.0);  // step 1 seen at launcher time 7.5
  EXPECT_TRUE(s.due(3, 8.0).empty());
  const auto fired = s.due(9, 8.5);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(kinds(s.due(20, 10.49)), std::vector<Kind>{}) << "the resume is 2 s after the pause fired";
  EXPECT_EQ(kinds(s.due(21, 10.5)), std::vector<Kind>{Kind::Resume});
  EXPECT_THROW(s.set_time(0, 1.0), std::out_of_range) << "it has fired";
  EXPECT_THROW(s.set_time(9, 1.0), std::out_of_range);
}

TEST(Schedule, AFollowUpCanBeFoundMovedAndCancelled) {
  Fault r = at_step(Kind::Restart, 5);
  r.after_s = 0.5;
  Schedule s({r, at_step(Kind::Kill, 5, "agent-2")});
  EXPECT_FALSE(s.follow_up_of(0)) << "nothing queued before it fires";
  ASSERT_EQ(s.due(5, 10.0).size(), 2u);
  const auto fu = s.follow_up_of(0);
  ASSERT_TRUE(fu);
  EXPECT_FALSE(s.follow_up_of(1)) << "a kill has no follow-up";
  // The target resolved only later: the new incarnation comes after_s after the real kill.
  s.set_time(*fu, 20.0 + 0.5);
  EXPECT_TRUE(s.due(6, 10.5).empty());
  EXPECT_EQ(s.due(7, 20.5).size(), 1u);
  Schedule t({r});
  (void)t.due(5, 0.0);
  t.cancel(*t.follow_up_of(0));
  EXPECT_EQ(t.pending(), 0u);
  EXPECT_TRUE(t.due(100, 100.0).empty());
}
