// The `swarm` command as a user meets it: every error named, plain messages, exit codes 0/2, and
// nothing started by validate or --dry-run. Runs the built binary; no test here starts a swarm.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/scenario/scenario.hpp"
#include "swarm_cli.hpp"

namespace fs = std::filesystem;

using namespace swarm::testing;

namespace {

fs::path write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

const char* kGood =
    "name: good\n"
    "field: {kind: bowl}\n"
    "agents: {count: 3, region: {min: [0, 0], max: [4, 4]}}\n"
    "stop: {max_steps: 20}\n";

}  // namespace

// ---- swarm validate -------------------------------------------------------------------------

TEST(Validate, AGoodFileIsValidWithExitZero) {
  const fs::path f = write(scratch("good") / "good.yaml", kGood);
  const Result r = run_swarm({"validate", f.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("valid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 agents"), std::string::npos) << r.out;
}

TEST(Validate, EveryErrorOfTheFileIsReportedWithItsLineAndKey) {
  const fs::path f = write(scratch("bad") / "bad.yaml",
                           "name: bad\n"                                                            // 1
                           "field: {kind: bowl}\n"                                                  // 2
                           "noise: {kind: gaussian, sigma: -1}\n"                                   // 3
                           "agents: {count: 3, region: {min: [0, 0], max: [4, 4]}, max_stpe: 1}\n"  // 4
                           "clock: {dt: 0}\n"                                                       // 5
                           "stop: {max_steps: 0}\n");                                               // 6
  const Result r = run_swarm({"validate", f.string()});
  EXPECT_EQ(r.code, 2);
  for (const std::string want : {"bad.yaml:3: noise.sigma: must be >= 0", "bad.yaml:4: agents.max_stpe: unknown key",
                                 "bad.yaml:5: clock.dt: must be in (0, 60], got 0",
                                 "bad.yaml:6: stop.max_steps: must be in [1, 10000000], got 0"})
    EXPECT_NE(r.err.find(want), std::string::npos) << "missing '" << want << "' in:\n" << r.err;
  EXPECT_NE(r.err.find("4 errors"), std::string::npos) << r.err;
}

TEST(Validate, JsonListsEveryErrorWithFileLineKeyAndMessage) {
  const fs::path f = write(scratch("badjson") / "b.yaml",
                           "field: {kind: bowl}\nagents: {count: 3, region: {min: [0, 0], max: [4, 4]}}\n"
                           "clock: {dt: -1, rate_hz: 0}\n");
  const Result r = run_swarm({"validate", f.string(), "--json"});
  EXPECT_EQ(r.code, 2);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["valid"].get<bool>());
  ASSERT_EQ(j["errors"].size(), 2u) << r.out;
  EXPECT_EQ(j["errors"][0]["key"], "clock.dt");
  EXPECT_EQ(j["errors"][0]["line"], 3);
  EXPECT_EQ(j["errors"][1]["key"], "clock.rate_hz");
}

TEST(Validate, WithoutAScenarioSaysWhatToGive) {
  const Result r = run_swarm({"validate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("needs a scenario"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("swarm validate bowl"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("A subcommand is required"), std::string::npos) << r.err;
}

TEST(Validate, EveryShippedScenarioIsValid) {
  for (const auto& s : swarm::scenario::list_scenarios(std::string(SWARM_SOURCE_DIR) + "/scenarios")) {
    const Result r = run_swarm({"validate", s.path});
    EXPECT_EQ(r.code, 0) << s.name << ":\n" << r.err;
  }
}

// ---- --set and --max-steps ------------------------------------------------------------------

TEST(Overrides, SetChangesAnyKeyAndMaxStepsIsTheStopKey) {
  const Result r = run_swarm(
      {"run", "bowl", "--dry-run", "--json", "--set", "agents.count=5", "--set", "seed=42", "--max-steps", "7"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["agents"], 5);
  EXPECT_EQ(j["seed"], 42);
  EXPECT_EQ(j["max_steps"], 7);
}

TEST(Overrides, ABadOverriddenValueIsReportedUnderItsKey) {
  const Result r = run_swarm({"validate", "bowl", "--set", "noise.percent=-3", "--set", "clock.dt=0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("noise.percent: must be >= 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("clock.dt: must be in (0, 60], got 0"), std::string::npos) << r.err;
}

TEST(Overrides, ASetThatIsNotKeyEqualsValueIsRefused) {
  const Result r = run_swarm({"validate", "bowl", "--set", "stop.max_steps"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("expected KEY.PATH=VALUE"), std::string::npos) << r.err;
}

TEST(Overrides, AnUnknownOverriddenKeyGetsTheNearestValidOne) {
  const Result r = run_swarm({"validate", "bowl", "--set", "stop.max_step=3"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("stop.max_step: unknown key 'max_step' (did you mean 'max_steps'?)"), std::string::npos)
      << r.err;
}

TEST(Overrides, SweepTakesThemToo) {
  // The bowl demo reaches its source in about 30 steps; stopped after 3, no episode gets there.
  const Result full = run_swarm({"sweep", "bowl", "--seeds", "1", "--json", "--quiet"});
  ASSERT_EQ(full.code, 0) << full.err;
  EXPECT_EQ(nlohmann::json::parse(full.out)["converged"], 1);
  const Result r = run_swarm({"sweep", "bowl", "--seeds", "1", "--json", "--quiet", "--max-steps", "3"});
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["converged"], 0) << r.out;
  EXPECT_GT(j["final_distance"]["median"].get<double>(), 5.0) << "three steps from the start, far from the source";
  const Result bad = run_swarm({"sweep", "bowl", "--seeds", "1", "--set", "stop.max_steps=0"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("stop.max_steps"), std::string::npos) << bad.err;
}

// ---- swarm run --dry-run and --agents ---------------------------------------------------------

TEST(DryRun, PrintsThePlanAndStartsNothing) {
  const fs::path out = scratch("dry") / "run";
  const Result r = run_swarm({"run", "bowl", "--dry-run", "--agents", "4", "--out", out.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  for (const std::string& want :
       std::vector<std::string>{"nothing was started", "agents:     4", "recorder, field_service, agent-0 .. agent-3",
                                "DDS domain: a free one", "run folder: " + out.string()})
    EXPECT_NE(r.out.find(want), std::string::npos) << "missing '" << want << "' in:\n" << r.out;
  EXPECT_FALSE(fs::exists(out)) << "a dry run creates no run folder";
}

TEST(DryRun, ABadScenarioExitsTwo) {
  const Result r = run_swarm({"run", "bowl", "--dry-run", "--set", "agents.count=0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("agents.count"), std::string::npos) << r.err;
}

TEST(Agents, ZeroGetsAPlainRange) {
  const Result r = run_swarm({"run", "bowl", "--agents", "0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--agents: must be a whole number from 1 to 100000, got 0"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("1797693"), std::string::npos) << r.err;
}

TEST(Agents, MoreThanADomainHoldsAreRefusedWithTheReasonBeforeAnythingStarts) {
  const fs::path out = scratch("toomany") / "run";
  const Result r = run_swarm({"run", "bowl", "--agents", "248", "--out", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--agents: must be in [1, 247] (250 DDS participants per domain), got 248"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing started";
  EXPECT_EQ(run_swarm({"run", "bowl", "--agents", "247", "--dry-run"}).code, 0);
}

// ---- suggestions ----------------------------------------------------------------------------

TEST(Suggestions, AMisspelledFlagGetsTheNearestOne) {
  const Result r = run_swarm({"run", "bowl", "--agent", "5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown option --agent (did you mean --agents?)"), std::string::npos) << r.err;
  const Result s = run_swarm({"validate", "bowl", "--sett", "a=1"});
  EXPECT_NE(s.err.find("did you mean --set?"), std::string::npos) << s.err;
}

TEST(Suggestions, SwarmAloneListsTheCommands) {
  const Result r = run_swarm({});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("give a command: run,"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("validate"), std::string::npos) << r.err;
}

// ---- scenario names -------------------------------------------------------------------------

TEST(ScenarioNames, TheReadingDropScenarioIsNamedAfterWhatItDrops) {
  const Result r = run_swarm({"scenarios"});
  EXPECT_NE(r.out.find("fault-drop-readings"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("fault-drop-measurements"), std::string::npos) << r.out;
  const auto sc =
      swarm::scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/fault-drop-readings.yaml");
  ASSERT_FALSE(sc.faults.empty());
  EXPECT_EQ(sc.faults[0].topic, "swarm/reading");
}

// ---- README's programs ----------------------------------------------------------------------

TEST(Readme, EveryProgramItNamesIsBuiltAndSaysWhichBuildMakesIt) {
  const std::string readme = slurp(std::string(SWARM_SOURCE_DIR) + "/README.md");
  const std::regex program(R"(\bswarm-[a-z]+(-[a-z]+)*\b)");
  std::set<std::string> named;
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), program); it != std::sregex_iterator(); ++it)
    named.insert(it->str());
  const auto what_builds = readme.find("What builds what");
  ASSERT_NE(what_builds, std::string::npos) << "README has a 'What builds what' paragraph";
  const std::string section = readme.substr(what_builds, readme.find("\n#", what_builds) - what_builds);
  for (const auto& p : named) {
    if (p == "swarm-dds-domain" || p == "swarm-test") continue;       // lock files and test folders, not programs
    if (!fs::exists(std::string(SWARM_BIN_DIR) + "/" + p)) continue;  // a folder or prefix name, not a program
    EXPECT_NE(section.find(p), std::string::npos) << p << " is not in README's 'What builds what'";
  }
  for (const std::string p :
       {"swarm-agent", "swarm-field-service", "swarm-recorder", "swarm-coordinator", "swarm-recorder-bench"}) {
    EXPECT_TRUE(named.count(p)) << p;
    EXPECT_TRUE(fs::exists(std::string(SWARM_BIN_DIR) + "/" + p)) << p << " is built by the full build";
  }
}

// ---- swarm compose --------------------------------------------------------------------------

TEST(Compose, TheScenarioIsMountedAsAPathNotAsANamedVolume) {
  const fs::path dir = scratch("compose");
  const Result r = run_swarm({"compose", "bowl", "-o", (dir / "compose.yaml").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = slurp(dir / "compose.yaml");
  EXPECT_NE(text.find("\"./scenario.yaml:/swarm/scenario.yaml:ro\""), std::string::npos) << text.substr(0, 2000);
  EXPECT_EQ(text.find("\"scenario.yaml:"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "scenario.yaml"));
}

TEST(Compose, AScenarioWithFaultsIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = scratch("compose-faults");
  const Result r = run_swarm({"compose", "fault-kill-member", "-o", (dir / "compose.yaml").string()});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("faults"), std::string::npos) << r.out << r.err;
  EXPECT_FALSE(fs::exists(dir / "compose.yaml"));
}

// ---- swarm runs -----------------------------------------------------------------------------

namespace {
// A run folder as swarm run leaves it (summary.json and a file of `bytes` bytes), changed
// `days_ago` days ago.
void fake_run(const fs::path& root, const std::string& name, const nlohmann::json& summary, double days_ago,
              std::size_t bytes = 100) {
  const fs::path d = root / name;
  write(d / "summary.json", summary.dump());
  write(d / "launcher.log", std::string(bytes, 'x'));
  const auto t = fs::file_time_type::clock::now() - std::chrono::duration_cast<fs::file_time_type::duration>(
                                                        std::chrono::duration<double>(days_ago * 86400.0));
  for (const auto& e : fs::directory_iterator(d)) fs::last_write_time(e.path(), t);
  fs::last_write_time(d, t);
}
fs::path three_runs() {
  const fs::path root = scratch("runs") / "runs";
  fake_run(root, "bowl-old", {{"scenario", "bowl"}, {"seed", 1}, {"converged", true}, {"reason", "converged"}}, 10);
  fake_run(root, "bowl-mid", {{"scenario", "bowl"}, {"seed", 2}, {"converged", false}, {"reason", "max_steps"}}, 3,
           5000);
  fake_run(root, "track-new",
           {{"scenario", "thesis-6.4.5-pair"},
            {"seed", 3},
            {"converged", false},
            {"reason", "max_steps"},
            {"tracking", nlohmann::json::object()}},
           0.5);
  fs::create_directories(root / "not-a-run");
  return root;
}
}  // namespace

TEST(Runs, ListsEachRunWithScenarioSeedVerdictAndSize) {
  const fs::path root = three_runs();
  const Result r = run_swarm({"runs", root.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)["runs"];
  ASSERT_EQ(j.size(), 3u) << r.out;  // oldest first; not-a-run is no run
  EXPECT_EQ(j[0]["scenario"], "bowl");
  EXPECT_EQ(j[0]["seed"], 1);
  EXPECT_EQ(j[0]["verdict"], "converged");
  EXPECT_EQ(j[1]["verdict"], "not converged (max_steps)");
  EXPECT_GE(j[1]["bytes"].get<std::uint64_t>(), 5000u);
  EXPECT_EQ(j[2]["verdict"], "completed (max_steps)");
  const Result text = run_swarm({"runs"}, root.parent_path());  // default: runs/ here
  EXPECT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("track-new"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("thesis-6.4.5-pair"), std::string::npos) << text.out;
}

TEST(Runs, PruneKeepsTheNewestOrRemovesTheOldWithoutAsking) {
  fs::path root = three_runs();
  Result r = run_swarm({"runs", root.string(), "--prune", "--keep", "1", "--dry-run"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count(r.out, "would remove"), 2u) << r.out;
  EXPECT_TRUE(fs::exists(root / "bowl-old"));
  r = run_swarm({"runs", root.string(), "--prune", "--keep", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(root / "bowl-old"));
  EXPECT_FALSE(fs::exists(root / "bowl-mid"));
  EXPECT_TRUE(fs::exists(root / "track-new"));
  EXPECT_TRUE(fs::exists(root / "not-a-run")) << "only run folders are pruned";

  root = three_runs();
  r = run_swarm({"runs", root.string(), "--prune", "--older-than", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(root / "bowl-old"));
  EXPECT_TRUE(fs::exists(root / "bowl-mid"));
  EXPECT_EQ(run_swarm({"runs", root.string(), "--prune"}).code, 2) << "--prune alone says what it needs";
}

// ---- completion -----------------------------------------------------------------------------

namespace {
// What the completion script offers for the words typed so far (the last is being completed).
std::string complete(const fs::path& script, const std::string& words) {
  const fs::path out = scratch("complete") / "out";
  const std::string cmd = "bash -c 'source " + script.string() + "; COMP_WORDS=(" + words +
                          "); COMP_CWORD=$((${#COMP_WORDS[@]}-1)); "
                          "_swarm; printf \"%s\\n\" \"${COMPREPLY[@]}\"' > " +
                          out.string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return slurp(out);
}
}  // namespace

TEST(Completion, BashCompletesSubcommandsOptionsAndScenarioNames) {
  const fs::path dir = scratch("completion");
  const Result r = run_swarm({"completion", "bash"});
  ASSERT_EQ(r.code, 0) << r.err;
  write(dir / "swarm.bash", r.out);
  const std::string bin = std::string(SWARM_BIN_DIR) + "/swarm";
  const std::string subs = complete(dir / "swarm.bash", bin + " \"\"");
  for (const std::string s :
       {"run", "validate", "runs", "scenarios", "sweep", "compose", "completion", "report", "check"})
    EXPECT_NE(subs.find(s + "\n"), std::string::npos) << s << " in:\n" << subs;
  EXPECT_EQ(complete(dir / "swarm.bash", bin + " ru"), "run\nruns\n");
  const std::string opts = complete(dir / "swarm.bash", bin + " run bowl --ag");
  EXPECT_NE(opts.find("--agents\n"), std::string::npos) << opts;
  EXPECT_NE(opts.find("--agent-arg\n"), std::string::npos) << opts;
  const std::string names = complete(dir / "swarm.bash", bin + " run fault-drop");
  EXPECT_NE(names.find("fault-drop-readings\n"), std::string::npos) << names;
  EXPECT_NE(complete(dir / "swarm.bash", bin + " validate thesis-7").find("thesis-7.4-cylinder"), std::string::npos);
}
