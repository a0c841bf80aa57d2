// The run's verdict on its record: what was lost, and that it is never "recorded everything".
#include <gtest/gtest.h>

#include "swarm/launcher/verdict.hpp"

using namespace swarm;
using nlohmann::json;

namespace {
// report::after_run's object of a run the recorder finished and checked.
json recorded(bool everything = true) {
  return {{"recording",
           {{"database", "r/run.db"},
            {"recorded_everything", everything},
            {"missing", everything ? json::array() : json::array({"3 of 40 swarm/pose samples from agent-1"})},
            {"unverified", json::array()},
            {"integrity", {{"readable", true}, {"finished", true}, {"last_step", 99}, {"problems", json::array()}}}}},
          {"errors", json::array()}};
}
launcher::ChildExit exit_of(int code, int signal) {
  launcher::ChildExit e;
  e.name = "recorder";
  e.pid = 4242;
  e.code = code;
  e.signal = signal;
  return e;
}
const auto none_injected = [](const launcher::ChildExit&) { return false; };
}  // namespace

TEST(Verdict, ARecorderThatExitedCleanlyLostNothing) {
  EXPECT_TRUE(launcher::recording_losses({exit_of(0, 0)}, none_injected, recorded()).empty());
}

TEST(Verdict, ASigkilledRecorderIsALossNamingTheSignal) {
  const auto lost = launcher::recording_losses({exit_of(-1, 9)}, none_injected, recorded());
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_NE(lost[0].find("the recorder (pid 4242) killed by signal 9"), std::string::npos) << lost[0];
}

TEST(Verdict, ARecorderThatFailedOnAFullDiskIsALoss) {
  json r = recorded();
  r["recording"]["recorded_everything"] = nullptr;  // it wrote no report
  const auto lost = launcher::recording_losses({exit_of(1, 0)}, none_injected, r);
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_NE(lost[0].find("exited with code 1"), std::string::npos) << lost[0];
  EXPECT_NE(lost[1].find("no loss check"), std::string::npos) << lost[1];
}

TEST(Verdict, AnInjectedKillOfTheRecorderIsStillALossAndSaysSo) {
  const auto lost = launcher::recording_losses(
      {exit_of(-1, 9), exit_of(0, 0)}, [](const auto&) { return true; }, recorded());
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_NE(lost[0].find("(an injected fault)"), std::string::npos) << lost[0];
}

TEST(Verdict, ADatabaseWithoutItsEndMarkerIsALoss) {
  json r = recorded();
  r["recording"]["integrity"] = {{"readable", true},
                                 {"finished", false},
                                 {"last_step", 40},
                                 {"problems", {"incomplete: the run has no end-of-run marker"}}};
  const auto lost = launcher::recording_losses({exit_of(0, 0)}, none_injected, r);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0], "run.db: incomplete: the run has no end-of-run marker");
}

TEST(Verdict, NoDatabaseAtAllIsALoss) {
  json r = recorded();
  r["recording"]["recorded_everything"] = nullptr;
  r["recording"]["integrity"] = nullptr;
  r["errors"] = {"r: no run.db in this folder (was the run recorded?)",
                 "no recorder.report.json: the recorder did not finish; recording not checked"};
  const auto lost = launcher::recording_losses({}, none_injected, r);
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_NE(lost[1].find("no run.db"), std::string::npos) << lost[1];
}

TEST(Verdict, MissingSamplesAreListedButAreNotALoss) {
  EXPECT_TRUE(launcher::recording_losses({exit_of(0, 0)}, none_injected, recorded(false)).empty());
}

TEST(Verdict, TheSummaryNeverSaysRecordedEverythingWhenSomethingWasLost) {
  json rec = recorded()["recording"];
  rec["lost"] = {"the recorder (pid 4242) killed by signal 9 (SIGKILL): ..."};
  const std::string text = launcher::recording_text(rec);
  EXPECT_EQ(text.find("recorded everything"), std::string::npos) << text;
  EXPECT_NE(text.find("INCOMPLETE"), std::string::npos) << text;
  EXPECT_NE(text.find("! lost: the recorder (pid 4242) killed by signal 9"), std::string::npos) << text;
  rec["lost"] = json::array();
  EXPECT_NE(launcher::recording_text(rec).find("recorded everything in r/run.db"), std::string::npos);
}
