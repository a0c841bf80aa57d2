// parse_ddsperf_ping: the figures swarm bench takes from Cyclone's own ping-pong.
#include "swarm/bench/ddsperf.hpp"

#include <gtest/gtest.h>

namespace swarm::bench {
namespace {

// As ddsperf 0.10.2 prints it (ping side), with the RSS lines in between.
const char* kPing =
    "[6898] 1.000  vm:6863 size 12 mean 40.100us min 10.500us 50% 30.000us 90% 50.000us 99% 900.000us max 9000.000us cnt 9000\n"
    "[6898] 1.000  rss:7.4MB vcsw:15455 ivcsw:15968 recvUC:13%+24%\n"
    "[6898] 2.000  vm:6863 size 12 mean 15.869us min 10.470us 50% 11.462us 90% 12.698us 99% 25.212us max 4430.732us cnt 31312\n"
    "[6898] 2.000  rss:7.5MB vcsw:15455 ivcsw:15968 recvUC:13%+24%\n"
    "[6898] 3.000  vm:6863 size 12 mean 18.259us min 10.450us 50% 11.427us 90% 12.719us 99% 28.118us max 2975.128us cnt 27009\n"
    "[6898] 4.000  vm:6863 size 12 mean 19.218us min 10.455us 50% 11.446us 90% 12.704us 99% 25.424us max 11952.149us cnt 26146\n";

TEST(DdsperfPing, TakesTheMedianOfTheIntervalsAfterTheFirstAndSumsTheirRoundTrips) {
  const auto r = parse_ddsperf_ping(kPing);
  ASSERT_FALSE(r.contains("error")) << r.dump();
  // Round trips: twice the printed figures (below).
  EXPECT_DOUBLE_EQ(r["median_us"].get<double>(), 2 * 11.446);
  EXPECT_DOUBLE_EQ(r["printed_median_us"].get<double>(), 11.446);
  EXPECT_DOUBLE_EQ(r["p99_us"].get<double>(), 2 * 25.424);
  EXPECT_DOUBLE_EQ(r["p99_max_us"].get<double>(), 2 * 28.118);
  EXPECT_EQ(r["roundtrips"].get<std::uint64_t>(), 31312u + 27009u + 26146u);
  EXPECT_EQ(r["intervals"].get<int>(), 3);
}

// ddsperf prints half of each round trip. In a ping-pong each ping waits for the last pong, so
// the round trips of an interval fill it: N x 2 x mean = 1 s. These are the last two lines of a
// run on this machine (ddsperf 0.10.2, listener mode, 2026-12-25); had it printed whole round
// trips, their count times their mean would cover half of each second.
TEST(DdsperfPing, CountsTwiceThePrintedLatencyAsTheRoundTripBecauseTheRoundTripsThenFillEachSecond) {
  const auto r = parse_ddsperf_ping(
      "[5350] 4.000  vm:5340 size 12 mean 15.883us min 11.041us 50% 12.558us 90% 19.925us 99% 54.951us max 4719.429us "
      "cnt 31314\n"
      "[5350] 5.000  vm:5340 size 12 mean 15.006us min 10.766us 50% 11.993us 90% 18.752us 99% 52.698us max 2488.501us "
      "cnt 33134\n");
  ASSERT_FALSE(r.contains("error")) << r.dump();
  EXPECT_NEAR(r["roundtrip_time_share"].get<double>(), 1.0, 0.01);  // 33,134 x 2 x 15.006 us in the second from 4 to 5
  EXPECT_DOUBLE_EQ(r["median_us"].get<double>(), 2 * 11.993);
}

TEST(DdsperfPing, UsesTheOnlyIntervalThereIsAndSaysWhenThereIsNone) {
  const auto one = parse_ddsperf_ping(
      "[1] 1.000  vm:2 size 12 mean 20.000us min 10.000us 50% 17.400us 90% 20.000us 99% 34.600us max 90.000us cnt 500\n");
  EXPECT_DOUBLE_EQ(one["median_us"].get<double>(), 34.8);
  EXPECT_EQ(one["intervals"].get<int>(), 1);
  const auto none = parse_ddsperf_ping(
      "dds_create_participant(domain 77) failed: -1\n"
      "[1] 1.000  vm:2 size 12 mean 0.000us min 0.000us 50% 0.000us 90% 0.000us 99% 0.000us max 0.000us cnt 0\n");
  ASSERT_TRUE(none.contains("error"));
  EXPECT_NE(none["error"].get<std::string>().find("no interval"), std::string::npos);
}

}  // namespace
}  // namespace swarm::bench
