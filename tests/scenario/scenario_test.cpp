#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "swarm/scenario/scenario.hpp"

namespace swarm::scenario {
namespace {

namespace fs = std::filesystem;
const std::string kShipped = std::string(SWARM_SOURCE_DIR) + "/scenarios";

const char* kMinimal =
    "field: {kind: bowl}\n"
    "agents: {region: {min: [0, 0], max: [1, 1]}}\n";

TEST(Scenario, EveryShippedScenarioParsesAndBuildsItsWorld) {
  const auto shipped = list_scenarios(kShipped);
  ASSERT_FALSE(shipped.empty()) << kShipped;
  for (const auto& s : shipped) {
    SCOPED_TRACE(s.path);
    Scenario sc;
    ASSERT_NO_THROW(sc = load_scenario_file(s.path));
    EXPECT_EQ(sc.name, s.name) << "a shipped scenario's name is its file name";
    EXPECT_FALSE(sc.description.empty());
    EXPECT_FALSE(s.description.empty());
    EXPECT_NO_THROW(field::World(sc.world, sc.seed));
    EXPECT_EQ(start_positions(sc, sc.agents.count).size(), static_cast<std::size_t>(sc.agents.count));
  }
}

TEST(Scenario, BowlIsTheReadmeDemoOfTheThesisBowl) {
  const Scenario s = load_scenario_file(resolve_scenario("bowl", kShipped));
  const field::World world(s.world, s.seed);
  EXPECT_EQ(world.field().kind(), "bowl");
  EXPECT_DOUBLE_EQ(world.field().value(Vec3(3, 4, 0)), 49.0 + 2 * 36.0);  // (x-10)^2 + 2(y-10)^2
  EXPECT_EQ(s.agents.count, 3);
  EXPECT_EQ(s.strategy.type, StrategyType::gradient);
  EXPECT_EQ(s.world.noise.kind, field::NoiseSpec::Kind::RelativePercent);
  EXPECT_LE(s.world.noise.percent, 5.0);
  EXPECT_EQ(s.world.latency.kind, field::LatencySpec::Kind::Constant);
  EXPECT_LE(s.world.latency.ms, 5.0);
  EXPECT_TRUE(s.clock.lockstep);
  EXPECT_LE(s.stop.max_steps, 150u);
  ASSERT_TRUE(s.stop.distance_tolerance.has_value());
  for (const Vec3& p : start_positions(s, 3)) EXPECT_GT(world.distance_to_source(p), 10.0) << p.transpose();
}

TEST(Scenario, BowlLatencyDelaysReadingsByALongTailAndOneStep) {
  const Scenario s = load_scenario_file(resolve_scenario("bowl-latency", kShipped));
  EXPECT_EQ(s.world.latency.kind, field::LatencySpec::Kind::LogNormal);
  EXPECT_DOUBLE_EQ(s.world.latency.median_ms, 5.0);
  EXPECT_EQ(s.world.latency.steps, 1u);
}

TEST(Scenario, AMinimalFileGetsTheDefaults) {
  const Scenario s = parse_scenario(kMinimal, "dir/minimal.yaml");
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.source_path, "dir/minimal.yaml");
  EXPECT_EQ(s.text, kMinimal);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.world.field.kind, field::FieldKind::bowl);
  EXPECT_TRUE(s.world.field.center.isApprox(Vec3(10, 10, 0)));
  EXPECT_EQ(s.world.noise.kind, field::NoiseSpec::Kind::None);
  EXPECT_EQ(s.world.latency.kind, field::LatencySpec::Kind::None);
  EXPECT_EQ(s.agents.count, 3);
  EXPECT_DOUBLE_EQ(s.agents.max_step, 0.5);
  EXPECT_EQ(s.agents.motion, Motion::single_integrator);
  EXPECT_EQ(s.strategy.type, StrategyType::gradient);
  EXPECT_DOUBLE_EQ(s.strategy.gradient.step, 0.5);
  EXPECT_DOUBLE_EQ(s.strategy.gradient.perturbation, 0.01);
  EXPECT_TRUE(s.clock.lockstep);
  EXPECT_EQ(s.clock.start, StartWhen::present);
  EXPECT_DOUBLE_EQ(s.clock.dt, 0.1);
  EXPECT_EQ(s.stop.max_steps, 500u);
  EXPECT_FALSE(s.stop.value_tolerance.has_value());
  EXPECT_FALSE(s.stop.require_all);
  EXPECT_EQ(s.on_agent_exit, OnAgentExit::keep_running);
}

TEST(Scenario, EverySectionIsReadIntoTheSpec) {
  const Scenario s = parse_scenario(R"(
name: thesis-6.3.2
description: |
  Thesis Sec. 6.3.2.
  Second line.
seed: 18446744073709551615
field: {kind: bowl, center: [1, 2], weights: [3, 4], offset: 5}
noise:
  kind: relative
  percent: 5
  distribution: gaussian
  schedule: [{from_step: 80, percent: 30}, {from_step: 250, percent: 5}]
latency: {kind: pareto, scale_ms: 2, alpha: 1.5, cap_ms: 100, steps: 2, drop: 0.25}
agents:
  positions: [[0, 0], [1, 0], [0, 1], [5, 5]]
  count: 3
  max_step: 0.7
  motion: unicycle
  max_turn_rate: 0.4
strategy: {type: gradient, step: 0.3, perturbation: 0.02}
clock: {mode: wallclock, dt: 0.05, rate_hz: 20, step_timeout_s: 2}
stop: {max_steps: 400, value_tolerance: 0.1, distance_tolerance: 0.5, require: all}
on_agent_exit: abort
)",
                                    "full.yaml");
  EXPECT_EQ(s.name, "thesis-6.3.2");
  EXPECT_EQ(s.description, "Thesis Sec. 6.3.2.\nSecond line.\n");
  EXPECT_EQ(s.seed, 18446744073709551615ULL);
  EXPECT_TRUE(s.world.field.center.isApprox(Vec3(1, 2, 0)));
  EXPECT_TRUE(s.world.field.weights.isApprox(Vec3(3, 4, 0)));
  EXPECT_DOUBLE_EQ(s.world.field.offset, 5);
  EXPECT_EQ(s.world.noise.relative, field::NoiseSpec::Relative::Gaussian);
  ASSERT_EQ(s.world.noise.schedule.size(), 2u);
  EXPECT_EQ(s.world.noise.schedule[1].from_step, 250u);
  EXPECT_DOUBLE_EQ(s.world.noise.schedule[0].level, 30);
  EXPECT_EQ(s.world.latency.kind, field::LatencySpec::Kind::Pareto);
  EXPECT_DOUBLE_EQ(s.world.latency.alpha, 1.5);
  EXPECT_DOUBLE_EQ(s.world.latency.cap_ms, 100);
  EXPECT_EQ(s.world.latency.steps, 2u);
  EXPECT_DOUBLE_EQ(s.world.latency.drop_probability, 0.25);
  EXPECT_EQ(s.agents.count, 3);
  EXPECT_EQ(s.agents.positions.size(), 4u);
  EXPECT_EQ(s.agents.motion, Motion::unicycle);
  EXPECT_DOUBLE_EQ(s.agents.max_turn_rate, 0.4);
  EXPECT_DOUBLE_EQ(s.strategy.gradient.step, 0.3);
  EXPECT_FALSE(s.clock.lockstep);
  EXPECT_DOUBLE_EQ(s.clock.rate_hz, 20);
  EXPECT_EQ(s.stop.max_steps, 400u);
  EXPECT_DOUBLE_EQ(*s.stop.value_tolerance, 0.1);
  EXPECT_TRUE(s.stop.require_all);
  EXPECT_EQ(s.on_agent_exit, OnAgentExit::abort);
}

TEST(Scenario, EveryFieldKindParsesWithItsParameters) {
  const Scenario light = parse_scenario(
      "field: {kind: light, source: [1, 0.5], scale: 0.3, max: 4000}\nagents: {positions: [[0, 0]]}\n", "l.yaml");
  EXPECT_TRUE(light.world.field.light_source.isApprox(Vec3(1, 0.5, 0)));
  EXPECT_DOUBLE_EQ(light.world.field.scale, 0.3);
  EXPECT_DOUBLE_EQ(light.world.field.max_reading, 4000);

  const Scenario plume = parse_scenario(
      "field:\n  kind: plume\n  base: 10\n  sources:\n    - {position: [1, 1], amplitude: 5, spread: 2}\n"
      "    - {position: [4, 4]}\nagents: {positions: [[0, 0]]}\n",
      "p.yaml");
  ASSERT_EQ(plume.world.field.sources.size(), 2u);
  EXPECT_DOUBLE_EQ(plume.world.field.sources[0].spread, 2);
  EXPECT_DOUBLE_EQ(plume.world.field.sources[1].amplitude, field::PlumeSource{}.amplitude);

  const Scenario cyl = parse_scenario(
      "field: {kind: cylinder3d, radius: 4.5, level: 20}\nagents: {positions: [[4.3, 0, 0]]}\n", "c.yaml");
  EXPECT_TRUE(cyl.world.field.center.isApprox(Vec3::Zero()));
  EXPECT_TRUE(cyl.agents.positions[0].isApprox(Vec3(4.3, 0, 0)));

  const Scenario ell = parse_scenario(
      "field: {kind: ellipsoid3d, semi_axes: [4.5, 3, 2]}\n"
      "agents: {count: 6, region: {min: [4, -0.5, -0.5], max: [4.5, 0.5, 0.5]}}\n",
      "e.yaml");
  EXPECT_TRUE(ell.world.field.semi_axes.isApprox(Vec3(4.5, 3, 2)));
  for (const Vec3& p : start_positions(ell, 6)) EXPECT_NE(p.z(), 0.0);
}

TEST(Scenario, EveryLatencyKindParses) {
  const std::pair<const char*, field::LatencySpec::Kind> kinds[] = {
      {"{kind: none}", field::LatencySpec::Kind::None},
      {"{kind: constant, ms: 3}", field::LatencySpec::Kind::Constant},
      {"{kind: uniform, min_ms: 1, max_ms: 2}", field::LatencySpec::Kind::Uniform},
      {"{kind: normal, mean_ms: 4, sd_ms: 1}", field::LatencySpec::Kind::Normal},
      {"{kind: lognormal, median_ms: 5, sigma: 0.5}", field::LatencySpec::Kind::LogNormal},
      {"{kind: pareto, scale_ms: 1, alpha: 2}", field::LatencySpec::Kind::Pareto},
  };
  for (const auto& [yaml, kind] : kinds) {
    const Scenario s = parse_scenario(std::string(kMinimal) + "latency: " + yaml + "\n", "lat.yaml");
    EXPECT_EQ(s.world.latency.kind, kind) << yaml;
  }
}

TEST(Scenario, StartPositionsAreDeterministicFromTheSeedAndInsideTheRegion) {
  Scenario s = parse_scenario("seed: 5\nfield: {kind: bowl}\nagents: {region: {min: [0, 1], max: [3, 2]}}\n", "r.yaml");
  const auto a = start_positions(s, 10);
  const auto b = start_positions(s, 10);
  ASSERT_EQ(a.size(), 10u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]);
    EXPECT_GE(a[i].x(), 0.0);
    EXPECT_LE(a[i].x(), 3.0);
    EXPECT_GE(a[i].y(), 1.0);
    EXPECT_LE(a[i].y(), 2.0);
    EXPECT_EQ(a[i].z(), 0.0);
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(a[i], a[j]);
  }
  // Agent i's start does not depend on how many agents there are.
  const auto c = start_positions(s, 3);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c[i], a[i]);
  s.seed = 6;
  EXPECT_NE(start_positions(s, 1)[0], a[0]);
}

TEST(Scenario, ExplicitStartPositionsAreUsedInOrder) {
  const Scenario s = parse_scenario("field: {kind: bowl}\nagents: {positions: [[1, 2], [3, 4], [5, 6]]}\n", "pos.yaml");
  EXPECT_EQ(s.agents.count, 3);
  const auto p = start_positions(s, 2);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1], Vec3(3, 4, 0));
  try {
    (void)start_positions(s, 4);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "agents.positions");
    EXPECT_NE(std::string(e.what()).find("pos.yaml"), std::string::npos);
  }
}

TEST(Scenario, ErrorTextIsFileLineKeyMessage) {
  EXPECT_STREQ(ScenarioError("f.yaml", 3, "noise.sigma", "bad").what(), "f.yaml:3: noise.sigma: bad");
  EXPECT_STREQ(ScenarioError("f.yaml", 0, "", "cannot read").what(), "f.yaml: cannot read");
}

TEST(Scenario, AMissingFileIsAnErrorNamingIt) {
  try {
    (void)load_scenario_file("/nonexistent/x.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.yaml");
  }
}

class ScenarioDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("swarm-scenarios-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    write("zeta.yaml", std::string("description: Last one\n") + kMinimal);
    write("alpha.yaml", std::string("description: |\n  First one\n  more\n") + kMinimal);
    write("notes.txt", "not a scenario");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  fs::path dir_;
};

TEST_F(ScenarioDir, ListsTheYamlFilesSortedByNameWithTheirDescription) {
  const auto list = list_scenarios(dir_.string());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].name, "alpha");
  EXPECT_EQ(list[0].description, "First one");
  EXPECT_EQ(list[1].name, "zeta");
  EXPECT_EQ(list[1].path, (dir_ / "zeta.yaml").string());
  EXPECT_TRUE(list_scenarios((dir_ / "missing").string()).empty());
}

TEST_F(ScenarioDir, ResolvesANameOrAPath) {
  EXPECT_EQ(resolve_scenario("alpha", dir_.string()), (dir_ / "alpha.yaml").string());
  EXPECT_EQ(resolve_scenario("alpha.yaml", dir_.string()), (dir_ / "alpha.yaml").string());
  const std::string path = (dir_ / "zeta.yaml").string();
  EXPECT_EQ(resolve_scenario(path, "/nonexistent"), path);
}

TEST_F(ScenarioDir, AnUnknownNameIsAnErrorListingWhatWasTried) {
  try {
    (void)resolve_scenario("alpah", dir_.string());
    FAIL();
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir_ / "alpah.yaml").string()), std::string::npos) << what;
    EXPECT_NE(what.find("did you mean 'alpha'"), std::string::npos) << what;
    EXPECT_NE(what.find("shipped: alpha, zeta"), std::string::npos) << what;
  }
}

// ---- every error at once, and --set ---------------------------------------------------------

TEST(ScenarioErrors, EveryBadValueAndUnknownKeyOfAFileIsReportedInTheFilesOrder) {
  try {
    (void)parse_scenario(
        "field: {kind: bowl, offset: x}\n"
        "agents: {region: {min: [0, 0], max: [1, 1]}, motoin: unicycle}\n"
        "clock: {dt: -1}\n"
        "colck: {}\n",
        "many.yaml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    const auto all = e.errors();
    ASSERT_EQ(all.size(), 4u) << e.what();
    EXPECT_EQ(all[0].key(), "colck");  // the top level's keys are checked first
    EXPECT_EQ(all[1].key(), "field.offset");
    EXPECT_EQ(all[1].line(), 1);
    EXPECT_EQ(all[2].key(), "agents.motoin");
    EXPECT_EQ(all[3].key(), "clock.dt");
    EXPECT_EQ(e.key(), "colck") << "the first error's fields";
    const std::string what = e.what();
    EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 3) << "one line per error";
  }
}

TEST(ScenarioErrors, ACheckOnTheAgentsIsSkippedWhenTheAgentsSectionIsBad) {
  try {
    (void)parse_scenario(
        "field: {kind: bowl}\nagents: {count: 0, region: {min: [0, 0], max: [1, 1]}}\n"
        "strategy: {type: cooperative}\n",
        "coop.yaml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.errors().size(), 1u) << e.what();  // not also "a cooperative group needs at least 3 agents"
    EXPECT_EQ(e.key(), "agents.count");
  }
}

TEST(ScenarioOverrides, SetReplacesAddsAndIndexesKeysAndTheTextIsTheOverriddenDocument) {
  const Scenario s = parse_scenario(kMinimal, "min.yaml",
                                    {parse_override("stop.max_steps=9"), parse_override("agents.region.max=[4, 5]"),
                                     parse_override("noise={kind: gaussian, sigma: 0.5}")});
  EXPECT_EQ(s.stop.max_steps, 9u);
  EXPECT_EQ(s.agents.region_max.y(), 5.0);
  EXPECT_EQ(s.world.noise.sigma, 0.5);
  const Scenario again = parse_scenario(s.text, "copy.yaml");  // what the run's processes read
  EXPECT_EQ(again.stop.max_steps, 9u);
  EXPECT_EQ(again.agents.region_max.y(), 5.0);
  const Scenario indexed = parse_scenario("field: {kind: bowl}\nagents: {positions: [[0, 0], [1, 1]]}\n", "p.yaml",
                                          {parse_override("agents.positions[1]=[3, 3]")});
  EXPECT_EQ(indexed.agents.positions[1].x(), 3.0);
}

TEST(ScenarioOverrides, ABadOverrideIsNamedByItsKeyWithoutALine) {
  try {
    (void)parse_scenario(kMinimal, "min.yaml", {parse_override("stop.max_steps=0")});
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "stop.max_steps");
    EXPECT_EQ(e.line(), 0) << "the value is not in the file";
  }
  EXPECT_THROW((void)parse_override("no-equals-sign"), ScenarioError);
  // An index beyond 2^64 is a ScenarioError too, not std::out_of_range (found by the scenario fuzzer).
  EXPECT_THROW((void)parse_scenario(kMinimal, "min.yaml", {parse_override("faults[033333333333333333333333].kind=x")}),
               ScenarioError);
  EXPECT_THROW((void)parse_scenario(kMinimal, "min.yaml", {parse_override("agents.positions[3]=[1, 1]")}),
               ScenarioError);
  EXPECT_THROW((void)parse_scenario(kMinimal, "min.yaml", {parse_override("field.kind.x=1")}), ScenarioError);
}

TEST(Scenario, ObserversAndExternalAgentsAreReadTyped) {
  const Scenario none = parse_scenario(kMinimal, "min.yaml");
  EXPECT_EQ(none.observers.count, 0);
  EXPECT_TRUE(none.agents.external.empty());
  const Scenario s = parse_scenario(
      "field: {kind: bowl}\n"
      "agents: {count: 4, region: {min: [0, 0], max: [1, 1]}, external: [3, 1]}\n"
      "observers: {count: 2, timeout_s: 5}\n",
      "ext.yaml");
  EXPECT_EQ(s.observers.count, 2);
  EXPECT_DOUBLE_EQ(s.observers.timeout_s, 5.0);
  EXPECT_EQ(s.agents.external, (std::vector<int>{1, 3}));
  EXPECT_TRUE(s.agents.is_external(3));
  EXPECT_FALSE(s.agents.is_external(0));
  // `swarm run --observers N` is this override.
  EXPECT_EQ(parse_scenario(kMinimal, "min.yaml", {parse_override("observers.count=1")}).observers.count, 1);
}

TEST(Scenario, TheClocksStartIsReadTypedAndAnotherWordIsAnErrorListingTheAllowedOnes) {
  const std::string base = "field: {kind: bowl}\nagents: {count: 2, region: {min: [0, 0], max: [1, 1]}}\n";
  EXPECT_EQ(parse_scenario(base + "clock: {start: met}\n", "met.yaml").clock.start, StartWhen::met);
  EXPECT_EQ(parse_scenario(base + "clock: {start: present}\n", "p.yaml").clock.start, StartWhen::present);
  EXPECT_EQ(parse_scenario(base, "p.yaml", {parse_override("clock.start=met")}).clock.start, StartWhen::met);
  try {
    (void)parse_scenario(base + "clock: {start: soon}\n", "soon.yaml");
    FAIL() << "accepted clock.start: soon";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "clock.start");
    EXPECT_EQ(e.line(), 3);
    const std::string what = e.what();
    EXPECT_NE(what.find("present"), std::string::npos) << what;
    EXPECT_NE(what.find("met"), std::string::npos) << what;
  }
}

TEST(Scenario, AnExternalAgentOutsideTheRunOrTwiceOrInSecureModeIsRejected) {
  const auto with = [](const std::string& agents_tail, const std::string& extra = "") {
    return "field: {kind: bowl}\nagents: {count: 2, region: {min: [0, 0], max: [1, 1]}" + agents_tail + "}\n" + extra;
  };
  const auto message = [](const std::string& text) {
    try {
      (void)parse_scenario(text, "ext.yaml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(with(", external: [2]")).find("agents.external[0]"), std::string::npos);
  EXPECT_NE(message(with(", external: [0, 0]")).find("listed twice"), std::string::npos);
  EXPECT_NE(message(with(", external: [1]", "security: secure\n")).find("plain mode"), std::string::npos);
  EXPECT_NE(message(with("", "observers: {count: 1000}\n")).find("observers.count"), std::string::npos);
  EXPECT_NE(message(with("", "observers: {count: 1, timeout_s: 0}\n")).find("observers.timeout_s"), std::string::npos);
}

// strategy.groups (one | many, many by default) and noise regions are read typed; a region whose
// max is below its min in a coordinate is refused with the key's path.
TEST(Scenario, TheGroupPolicyAndNoiseRegionsAreReadTyped) {
  const std::string base = "field: {kind: bowl}\nagents: {count: 4, region: {min: [0, 0], max: [1, 1]}}\n";
  const Scenario many = parse_scenario(base + "strategy: {type: switching}\n", "g.yaml");
  EXPECT_EQ(many.strategy.switching.groups, Groups::many);
  const Scenario one = parse_scenario(base + "strategy: {type: switching, groups: one}\n", "g.yaml");
  EXPECT_EQ(one.strategy.switching.groups, Groups::one);
  const Scenario r = parse_scenario(
      base + "noise: {kind: gaussian, sigma: 0.1, regions: [{min: [0, -1], max: [2, 1], sigma: 3}]}\n", "r.yaml");
  ASSERT_EQ(r.world.noise.regions.size(), 1u);
  EXPECT_DOUBLE_EQ(r.world.noise.regions[0].level, 3.0);
  EXPECT_DOUBLE_EQ(r.world.noise.regions[0].max.x(), 2.0);
  EXPECT_EQ(r.world.noise.dims, 2);
  try {
    (void)parse_scenario(
        base + "noise: {kind: gaussian, sigma: 0.1, regions: [{min: [3, 0], max: [2, 1], sigma: 3}]}\n", "bad.yaml");
    FAIL() << "a region with max < min was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("noise.regions[0].max"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_scenario(base + "strategy: {type: switching, groups: two}\n", "g.yaml"), ScenarioError);
}

}  // namespace
}  // namespace swarm::scenario
