// The run-size part of the Cyclone config (dds::sizing_fragment): what it sets, and that Cyclone
// accepts the shipped file with it.
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "swarm/dds/config.hpp"
#include "swarm/runtime/process.hpp"

using namespace swarm;

TEST(DdsSizing, ASmallRunNarrowsTheParticipantIndexRangeAndKeepsCyclonesQuickHeartbeat) {
  EXPECT_EQ(dds::sizing_fragment(19),
            "<Discovery><MaxAutoParticipantIndex>27</MaxAutoParticipantIndex></Discovery>"
            "<Internal><HeartbeatInterval>100ms</HeartbeatInterval></Internal>");
  EXPECT_EQ(dds::timing_fragment(dds::kLargeRunProcesses),
            "<Internal><HeartbeatInterval>576ms</HeartbeatInterval></Internal>");
  EXPECT_EQ(dds::lease_for_processes(3), 5);
}

TEST(DdsSizing, TheHeartbeatSlowsWithTheSquareOfTheRunSoThatItsTrafficStaysFlat) {
  EXPECT_EQ(dds::heartbeat_ms_for_processes(1), 100);
  EXPECT_EQ(dds::heartbeat_ms_for_processes(20), 100);
  EXPECT_EQ(dds::heartbeat_ms_for_processes(40), 400);
  int previous = 0;
  for (int n = 1; n <= 300; ++n) {
    const int ms = dds::heartbeat_ms_for_processes(n);
    EXPECT_GE(ms, previous) << n << " processes";
    EXPECT_LE(ms, 4000) << n << " processes";
    previous = ms;
  }
  EXPECT_EQ(dds::heartbeat_ms_for_processes(dds::kLargeRunProcesses + 1), 4000);
}

TEST(DdsSizing, ALargeRunGetsALeaseThatGrowsWithItAndSlowerHeartbeats) {
  const std::string x = dds::sizing_fragment(131);
  EXPECT_NE(x.find("<MaxAutoParticipantIndex>139</MaxAutoParticipantIndex>"), std::string::npos) << x;
  EXPECT_NE(x.find("<LeaseDuration>21s</LeaseDuration>"), std::string::npos) << x;
  EXPECT_NE(x.find("<HeartbeatInterval>4000ms</HeartbeatInterval>"), std::string::npos) << x;
  EXPECT_NE(x.find("<MultipleReceiveThreads>false</MultipleReceiveThreads>"), std::string::npos) << x;
  EXPECT_EQ(dds::lease_for_processes(dds::kLargeRunProcesses + 1), 8);
  EXPECT_EQ(dds::lease_for_processes(203), 30);
  EXPECT_EQ(dds::lease_for_processes(1000), 30);
  EXPECT_EQ(dds::timing_fragment(131), x.substr(x.find("</Discovery>") + 12));
}

TEST(DdsSizing, TheIndexRangeStaysWithinWhatTheShippedPortsAllow) {
  EXPECT_NE(dds::sizing_fragment(400).find("<MaxAutoParticipantIndex>250<"), std::string::npos);
  EXPECT_THROW(dds::sizing_fragment(0), std::invalid_argument);
  EXPECT_THROW(dds::timing_fragment(0), std::invalid_argument);
}

TEST(DdsSizing, CycloneAcceptsTheShippedConfigWithEitherFragment) {
  const runtime::DomainLease lease;
  for (const int n : {10, 40, 131}) {
    const std::string uri = "file://" + runtime::share_path("deploy/cyclonedds.xml") + "," + dds::sizing_fragment(n);
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(lease.domain()), uri.c_str());
    ASSERT_GT(d, 0) << uri << ": " << dds_strretcode(d);
    const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(lease.domain()), nullptr, nullptr);
    EXPECT_GT(p, 0) << uri;
    dds_delete(d);
  }
}
