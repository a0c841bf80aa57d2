#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "stats.hpp"
#include "swarm/field/world.hpp"

namespace swarm::field {
namespace {

WorldSpec noisy_bowl() {
  WorldSpec w;  // bowl by default
  w.noise.kind = NoiseSpec::Kind::RelativePercent;
  w.noise.percent = 5;
  w.latency.kind = LatencySpec::Kind::LogNormal;
  w.latency.median_ms = 5;
  w.latency.sigma = 0.5;
  w.latency.steps = 1;
  w.latency.drop_probability = 0.1;
  return w;
}

msg::Pose pose(msg::AgentId agent, msg::Step step, const Vec3& at = Vec3(3, 4, 0), std::uint32_t incarnation = 0) {
  msg::Pose p;
  p.agent_id = agent;
  p.step = step;
  p.position = at;
  p.incarnation = incarnation;
  return p;
}

using Key = std::tuple<msg::AgentId, msg::Step>;

TEST(World, SameSeedAgentAndStepGiveTheSameReadingWhateverTheCallOrder) {
  const World forward(noisy_bowl(), 2024);
  std::map<Key, Answer> first;
  std::vector<Key> order;
  for (msg::AgentId a = 0; a < 5; ++a)
    for (msg::Step s = 0; s < 40; ++s) {
      first[{a, s}] = forward.answer(pose(a, s), 1.0);
      order.emplace_back(a, s);
    }
  // Another World with the same seed, asked in a scrambled order, interleaved with other calls.
  const World other(noisy_bowl(), 2024);
  std::reverse(order.begin(), order.end());
  std::rotate(order.begin(), order.begin() + 37, order.end());
  for (const auto& [a, s] : order) {
    (void)other.answer(pose(a + 100, s + 7), 2.0);
    const Answer x = other.answer(pose(a, s), 1.0);
    const Answer& y = first.at({a, s});
    EXPECT_EQ(x.reading.value, y.reading.value);
    EXPECT_EQ(x.delay_ms, y.delay_ms);
    EXPECT_EQ(x.dropped, y.dropped);
  }
}

TEST(World, DifferentStepsAgentsIncarnationsAndSeedsGiveDifferentNoise) {
  const World w(noisy_bowl(), 1);
  const double base = w.answer(pose(1, 10), 0).reading.value;
  EXPECT_NE(w.answer(pose(1, 11), 0).reading.value, base);
  EXPECT_NE(w.answer(pose(2, 10), 0).reading.value, base);
  EXPECT_NE(w.answer(pose(1, 10, Vec3(3, 4, 0), 1), 0).reading.value, base);
  EXPECT_NE(World(noisy_bowl(), 2).answer(pose(1, 10), 0).reading.value, base);
  // Over many steps at one place, no two readings coincide.
  std::vector<double> values;
  for (msg::Step s = 0; s < 200; ++s) values.push_back(w.answer(pose(1, s), 0).reading.value);
  std::sort(values.begin(), values.end());
  EXPECT_EQ(std::adjacent_find(values.begin(), values.end()), values.end());
}

TEST(World, ReadingCarriesThePoseStepPositionAndTimes) {
  const World w(noisy_bowl(), 5);
  const Vec3 at(2.5, 7.0, 0.0);
  const Answer a = w.answer(pose(9, 33, at), 12.5);
  EXPECT_EQ(a.reading.agent_id, 9u);
  EXPECT_EQ(a.reading.step, 33u);
  EXPECT_EQ(a.reading.deliver_step, 34u);  // latency.steps = 1
  EXPECT_TRUE(a.reading.position.isApprox(at));
  EXPECT_DOUBLE_EQ(a.reading.taken_time_s, 12.5);
  EXPECT_GT(a.delay_ms, 0.0);
  EXPECT_DOUBLE_EQ(a.reading.latency_ms, a.delay_ms);
  EXPECT_DOUBLE_EQ(a.reading.delivered_time_s, 12.5 + a.delay_ms / 1000.0);
  EXPECT_EQ(a.reading.dropped, a.dropped);
  const double z = w.field().value(at);
  EXPECT_LE(std::abs(a.reading.value - z), 0.05 * z + 1e-12);
}

TEST(World, ReadingsAreTheFieldValuePlusUnbiasedNoise) {
  const World w(noisy_bowl(), 77);
  const Vec3 at(4, 6, 0);
  const double z = w.field().value(at);
  std::vector<double> values;
  int dropped = 0;
  for (msg::Step s = 0; s < test::kSamples; ++s) {
    const Answer a = w.answer(pose(3, s, at), 0);
    values.push_back(a.reading.value);
    dropped += a.dropped;
  }
  const auto st = test::stats_of(values);
  const double sd = 0.05 * z / std::sqrt(3.0);
  EXPECT_NEAR(st.mean, z, 5 * sd / 100);
  EXPECT_NEAR(st.sd, sd, 0.03 * sd);
  EXPECT_NEAR(dropped / double(test::kSamples), 0.1, 0.015);
}

TEST(World, NoiseDoesNotDependOnTheLatencySettings) {
  WorldSpec quiet = noisy_bowl();
  quiet.latency = LatencySpec{};
  const World a(noisy_bowl(), 3), b(quiet, 3);
  for (msg::Step s = 0; s < 50; ++s)
    EXPECT_EQ(a.answer(pose(0, s), 0).reading.value, b.answer(pose(0, s), 0).reading.value);
}

TEST(World, LightReadingsStayWithinTheSensorRange) {
  WorldSpec spec;
  spec.field = default_field_spec(FieldKind::light);
  spec.noise.kind = NoiseSpec::Kind::Gaussian;
  spec.noise.sigma = 300;
  const World w(spec, 1);
  const Vec3 bulb = spec.field.light_source;
  for (msg::Step s = 0; s < 500; ++s) {
    const double near = w.answer(pose(0, s, bulb), 0).reading.value;
    const double far = w.answer(pose(1, s, bulb + Vec3(50, 0, 0)), 0).reading.value;
    EXPECT_GE(near, 0.0);
    EXPECT_LE(far, 5000.0);
  }
}

TEST(World, ReportsTheDistanceToTheNearestSource) {
  const World w(WorldSpec{}, 1);
  EXPECT_DOUBLE_EQ(w.distance_to_source(Vec3(13, 14, 0)), 5.0);
  EXPECT_DOUBLE_EQ(w.field().z_min(), 0.0);
}

TEST(World, RejectsAnInvalidField) {
  WorldSpec spec;
  spec.field = default_field_spec(FieldKind::cylinder3d);
  spec.field.radius = 0.0;
  EXPECT_THROW(World(spec, 1), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::field
