#include <gtest/gtest.h>

#include <cmath>

#include "stats.hpp"
#include "swarm/field/latency.hpp"

namespace swarm::field {
namespace {

using test::kSamples;
using test::stats_of;
using K = LatencySpec::Kind;

struct Drawn {
  std::vector<double> ms;
  int dropped = 0;
};

Drawn draw(const LatencySpec& spec, std::uint64_t seed = 7) {
  const LatencyModel m(spec);
  Rng rng(seed);
  Drawn d;
  for (int i = 0; i < kSamples; ++i) {
    const auto s = m.sample(rng);
    d.ms.push_back(s.ms);
    d.dropped += s.dropped ? 1 : 0;
    EXPECT_EQ(s.steps, spec.steps);
  }
  return d;
}

TEST(LatencyModel, NoneIsInstantAndNeverDrops) {
  const auto d = draw(LatencySpec{});
  const auto st = stats_of(d.ms);
  EXPECT_EQ(st.max, 0.0);
  EXPECT_EQ(d.dropped, 0);
  EXPECT_EQ(LatencyModel(LatencySpec{}).mean_ms(), 0.0);
}

TEST(LatencyModel, ConstantDelayIsAlwaysTheSame) {
  LatencySpec s;
  s.kind = K::Constant;
  s.ms = 2.5;
  s.steps = 1;
  const auto st = stats_of(draw(s).ms);
  EXPECT_EQ(st.min, 2.5);
  EXPECT_EQ(st.max, 2.5);
  EXPECT_EQ(LatencyModel(s).mean_ms(), 2.5);
}

TEST(LatencyModel, UniformDelayCoversItsRangeWithTheRightMeanAndSpread) {
  LatencySpec s;
  s.kind = K::Uniform;
  s.min_ms = 1;
  s.max_ms = 9;
  const auto st = stats_of(draw(s).ms);
  const double sd = 8 / std::sqrt(12.0);
  EXPECT_GE(st.min, 1.0);
  EXPECT_LE(st.max, 9.0);
  EXPECT_NEAR(st.mean, 5.0, 5 * sd / 100);
  EXPECT_NEAR(st.sd, sd, 0.03 * sd);
  EXPECT_DOUBLE_EQ(LatencyModel(s).mean_ms(), 5.0);
}

TEST(LatencyModel, NormalDelayHasTheConfiguredMeanAndSpread) {
  LatencySpec s;
  s.kind = K::Normal;
  s.mean_ms = 10;
  s.sd_ms = 2;
  const auto st = stats_of(draw(s).ms);
  EXPECT_NEAR(st.mean, 10.0, 5 * 2.0 / 100);
  EXPECT_NEAR(st.sd, 2.0, 0.05);
  EXPECT_NEAR(LatencyModel(s).mean_ms(), 10.0, 1e-4);  // truncation at -5 sd: +3e-6
}

TEST(LatencyModel, NormalDelayIsTruncatedAtZeroNeverNegative) {
  LatencySpec s;
  s.kind = K::Normal;
  s.mean_ms = 1;
  s.sd_ms = 2;
  const auto st = stats_of(draw(s).ms);
  EXPECT_GE(st.min, 0.0);
  EXPECT_LT(st.min, 0.01);
  // The truncated normal's mean, 1 + 2 phi(-0.5) / (1 - Phi(-0.5)) = 2.0183.
  const double expected = LatencyModel(s).mean_ms();
  EXPECT_NEAR(expected, 2.0183, 1e-3);
  EXPECT_NEAR(st.mean, expected, 0.05);
}

TEST(LatencyModel, LogNormalDelayHasTheConfiguredMedianAndMean) {
  LatencySpec s;
  s.kind = K::LogNormal;
  s.median_ms = 5;
  s.sigma = 0.5;
  const auto d = draw(s);
  const auto st = stats_of(d.ms);
  EXPECT_NEAR(st.median, 5.0, 0.1);
  const double mean = 5.0 * std::exp(0.125);
  EXPECT_DOUBLE_EQ(LatencyModel(s).mean_ms(), mean);
  EXPECT_NEAR(st.mean, mean, 0.1);
  std::vector<double> logs;
  for (double v : d.ms) logs.push_back(std::log(v));
  const auto ls = stats_of(logs);
  EXPECT_NEAR(ls.mean, std::log(5.0), 0.015);
  EXPECT_NEAR(ls.sd, 0.5, 0.015);
  EXPECT_GT(st.min, 0.0);
}

TEST(LatencyModel, ParetoDelayHasALongTailAboveItsScale) {
  LatencySpec s;
  s.kind = K::Pareto;
  s.scale_ms = 2;
  s.alpha = 3;
  const auto st = stats_of(draw(s).ms);
  EXPECT_GE(st.min, 2.0);
  EXPECT_NEAR(st.median, 2.0 * std::pow(2.0, 1.0 / 3.0), 0.05);
  EXPECT_DOUBLE_EQ(LatencyModel(s).mean_ms(), 3.0);
  EXPECT_NEAR(st.mean, 3.0, 0.1);
  EXPECT_GT(st.max, 20.0);  // P(X > 10 x_m) = 1e-3: ~10 of 10k samples
  s.alpha = 1;
  EXPECT_TRUE(std::isinf(LatencyModel(s).mean_ms()));
}

TEST(LatencyModel, CapClampsTheLongTail) {
  LatencySpec s;
  s.kind = K::Pareto;
  s.scale_ms = 2;
  s.alpha = 1.5;
  s.cap_ms = 10;
  const auto st = stats_of(draw(s).ms);
  EXPECT_LE(st.max, 10.0);
  EXPECT_DOUBLE_EQ(st.max, 10.0);
}

TEST(LatencyModel, DropsReadingsAtTheConfiguredRate) {
  for (const double p : {0.0, 0.05, 0.2, 1.0}) {
    LatencySpec s;
    s.kind = K::Constant;
    s.ms = 1;
    s.drop_probability = p;
    const double rate = static_cast<double>(draw(s).dropped) / kSamples;
    EXPECT_NEAR(rate, p, 5 * std::sqrt(p * (1 - p) / kSamples) + 1e-12) << p;
  }
}

TEST(LatencyModel, DelayOfAKeptReadingDoesNotDependOnTheDropProbability) {
  LatencySpec a;
  a.kind = K::LogNormal;
  a.median_ms = 5;
  a.sigma = 0.5;
  LatencySpec b = a;
  b.drop_probability = 0.3;
  EXPECT_EQ(draw(a, 5).ms, draw(b, 5).ms);
}

TEST(LatencyModel, KindsHaveTheirScenarioNames) {
  EXPECT_STREQ(to_string(K::None), "none");
  EXPECT_STREQ(to_string(K::Constant), "constant");
  EXPECT_STREQ(to_string(K::Uniform), "uniform");
  EXPECT_STREQ(to_string(K::Normal), "normal");
  EXPECT_STREQ(to_string(K::LogNormal), "lognormal");
  EXPECT_STREQ(to_string(K::Pareto), "pareto");
}

}  // namespace
}  // namespace swarm::field
