// The run-size part of the Cyclone config (dds::sizing_fragment): what it sets, and that Cyclone
// accepts the shipped file with it.
#include <gtest/gtest.h>
#include <dds/dds.h>

#include <stdexcept>
#include <string>

#include "swarm/dds/config.hpp"
#include "swarm/runtime/process.hpp"

using namespace swarm;

TEST(DdsSizing, ASmallRunOnlyNarrowsTheParticipantIndexRange) {
  EXPECT_EQ(dds::sizing_fragment(19), "<Discovery><MaxAutoParticipantIndex>27</MaxAutoParticipantIndex></Discovery>");
  EXPECT_EQ(dds::large_run_fragment(dds::kLargeRunProcesses), "");
  EXPECT_EQ(dds::lease_for_processes(3), 5);
}

TEST(DdsSizing, ALargeRunGetsALeaseThatGrowsWithItAndSlowerHeartbeats) {
  const std::string x = dds::sizing_fragment(131);
  EXPECT_NE(x.find("<MaxAutoParticipantIndex>139</MaxAutoParticipantIndex>"), std::string::npos) << x;
  EXPECT_NE(x.find("<LeaseDuration>21s</LeaseDuration>"), std::string::npos) << x;
  EXPECT_NE(x.find("<HeartbeatInterval>4s</HeartbeatInterval>"), std::string::npos) << x;
  EXPECT_NE(x.find("<MultipleReceiveThreads>false</MultipleReceiveThreads>"), std::string::npos) << x;
  EXPECT_EQ(dds::lease_for_processes(dds::kLargeRunProcesses + 1), 8);
  EXPECT_EQ(dds::lease_for_processes(203), 30);
  EXPECT_EQ(dds::lease_for_processes(1000), 30);
  EXPECT_EQ(dds::large_run_fragment(131), x.substr(x.find("</Discovery>") + 12));
}

TEST(DdsSizing, TheIndexRangeStaysWithinWhatTheShippedPortsAllow) {
  EXPECT_NE(dds::sizing_fragment(400).find("<MaxAutoParticipantIndex>250<"), std::string::npos);
  EXPECT_THROW(dds::sizing_fragment(0), std::invalid_argument);
}

TEST(DdsSizing, CycloneAcceptsTheShippedConfigWithEitherFragment) {
  const runtime::DomainLease lease;
  for (const int n : {10, 131}) {
    const std::string uri = "file://" + runtime::share_path("deploy/cyclonedds.xml") + "," + dds::sizing_fragment(n);
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(lease.domain()), uri.c_str());
    ASSERT_GT(d, 0) << uri << ": " << dds_strretcode(d);
    const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(lease.domain()), nullptr, nullptr);
    EXPECT_GT(p, 0) << uri;
    dds_delete(d);
  }
}
