// The IDL's sequence bounds (idl/swarm.idl, MAX_*) hold on swarm's own writers: a sample within
// a bound is written, one over it is refused by Cyclone's serializer and dds::Writer throws.
#include <gtest/gtest.h>

#include "swarm.h"
#include "swarm/dds/topics.hpp"
#include "swarm/runtime/process.hpp"

using namespace swarm;

TEST(IdlBounds, AReadingWithMoreBearingsThanTheBoundIsRefusedByItsWriter) {
  const runtime::DomainLease lease;
  dds::Participant p(dds::ParticipantOptions{static_cast<dds_domainid_t>(lease.domain())});
  dds::Writer<msg::Reading> w(p, dds::agent_partition(0));
  msg::Reading r;
  r.bearings.assign(swarm_msg_MAX_TARGETS, 0.5);
  EXPECT_NO_THROW(w.write(r));
  r.bearings.push_back(0.5);
  EXPECT_THROW(w.write(r), dds::DdsError);
  EXPECT_EQ(w.written(), 1u);
}

TEST(IdlBounds, AGroupEstimateWithALargerFilterStateThanTheBoundIsRefusedByItsWriter) {
  const runtime::DomainLease lease;
  dds::Participant p(dds::ParticipantOptions{static_cast<dds_domainid_t>(lease.domain())});
  dds::Writer<msg::GroupEstimate> w(p);
  msg::GroupEstimate e;
  e.group_id = 1;
  e.state.assign(swarm_msg_MAX_FILTER_STATE, 1.0);
  e.covariance.assign(swarm_msg_MAX_COVARIANCE, 0.0);
  e.hessian.assign(swarm_msg_MAX_HESSIAN, 0.0);
  EXPECT_NO_THROW(w.write(e));
  e.state.push_back(1.0);
  EXPECT_THROW(w.write(e), dds::DdsError);
}
