// Every topic type survives a trip through Cyclone DDS (loopback, the shipped config).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "dds_test_support.hpp"
#include "swarm/dds/topics.hpp"

using namespace swarm;
using namespace std::chrono_literals;

namespace {
// `identity`: the process the writer speaks for (the readers' ingress checks accept a sample by
// the identity of its writer).
template <typename M>
M roundtrip(const M& m, const std::string& identity, const std::string& partition = {}) {
  dds::ParticipantOptions po;
  po.identity = identity;
  dds::Participant p(po);
  dds::Reader<M> r(p, partition);
  dds::Writer<M> w(p, partition);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (w.matched_readers() == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(5ms);
  w.write(m);
  dds::WaitSet ws(p);
  ws.attach(r);
  while (std::chrono::steady_clock::now() < deadline) {
    ws.wait(100ms);
    for (auto& s : r.take())
      if (s.valid) return s.data;
  }
  ADD_FAILURE() << "no sample of " << dds::Topic<M>::name << " within 5 s";
  return M{};
}
}  // namespace

TEST(DdsRoundTrip, PoseKeepsEveryField) {
  msg::Pose m;
  m.agent_id = 7;
  m.incarnation = 2;
  m.step = 1234567890123ULL;
  m.time_s = 12.5;
  m.position = Vec3(1.5, -2.25, 3.125);
  m.velocity = Vec3(0.1, 0.2, 0.3);
  m.heading = 1.25;
  m.mode = msg::Mode::Cooperative;
  m.group_id = (7ULL << 32) | 3;
  const msg::Pose r = roundtrip(m, "agent-7");
  EXPECT_EQ(r.agent_id, 7u);
  EXPECT_EQ(r.incarnation, 2u);
  EXPECT_EQ(r.step, m.step);
  EXPECT_EQ(r.position, m.position);
  EXPECT_EQ(r.velocity, m.velocity);
  EXPECT_EQ(r.heading, 1.25);
  EXPECT_EQ(r.mode, msg::Mode::Cooperative);
  EXPECT_EQ(r.group_id, m.group_id);
}

TEST(DdsRoundTrip, ReadingTravelsInItsAgentsPartition) {
  msg::Reading m;
  m.agent_id = 3;
  m.step = 5;
  m.deliver_step = 6;
  m.value = 42.5;
  m.bearings = {0.1, -0.2};
  m.latency_ms = 5.5;
  m.dropped = false;
  const msg::Reading r = roundtrip(m, "field_service", dds::agent_partition(3));
  EXPECT_EQ(r.deliver_step, 6u);
  EXPECT_EQ(r.value, 42.5);
  EXPECT_EQ(r.bearings, m.bearings);
  EXPECT_EQ(r.latency_ms, 5.5);
}

TEST(DdsRoundTrip, AnotherAgentsPartitionDoesNotSeeTheReading) {
  dds::ParticipantOptions po;
  po.identity = "field_service";
  dds::Participant p(po);
  dds::Reader<msg::Reading> mine(p, dds::agent_partition(1));
  dds::Reader<msg::Reading> all(p, dds::kAllAgentsPartition);
  dds::Writer<msg::Reading> w(p, dds::agent_partition(2));
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (w.matched_readers() < 1 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(5ms);
  msg::Reading m;
  m.agent_id = 2;
  w.write(m);
  std::size_t got_all = 0;
  while (got_all == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
    got_all += all.take().size();
  }
  EXPECT_EQ(got_all, 1u);
  EXPECT_TRUE(mine.take().empty());
  EXPECT_EQ(w.matched_readers(), 1u);
}

TEST(DdsRoundTrip, GroupMessageKeepsSequencesAndStrings) {
  msg::GroupMessage m;
  m.sender = 4;
  m.seq = 99;
  m.kind = msg::GroupMsgKind::Commit;
  m.request_id = (4ULL << 32) | 1;
  m.group_id = 77;
  m.epoch = 3;
  m.recipients = {1, 2};
  m.members = {4, 1, 2};
  m.n_min = 3;
  m.reason = "committed";
  const msg::GroupMessage r = roundtrip(m, "agent-4");
  EXPECT_EQ(r.kind, msg::GroupMsgKind::Commit);
  EXPECT_EQ(r.recipients, m.recipients);
  EXPECT_EQ(r.members, m.members);
  EXPECT_EQ(r.reason, "committed");
  EXPECT_EQ(r.request_id, m.request_id);
}

TEST(DdsRoundTrip, GroupEstimateKeepsTheFilterState) {
  msg::GroupEstimate m;
  m.group_id = 5;
  m.step = 10;
  m.estimator_id = 2;
  m.center = Vec3(1, 2, 0);
  m.value = 3.5;
  m.gradient = Vec3(0.5, -0.5, 0);
  m.state = {3.5, 0.5, -0.5};
  m.covariance = {1, 0, 0, 0, 2, 0, 0, 0, 3};
  m.hessian = {2, 0, 0, 4};
  m.targets = {{1, Vec3(1, 1, 0)}, {2, Vec3(2, 2, 0)}};
  m.snr = 12.0;
  m.filter = "hinf";
  const msg::GroupEstimate r = roundtrip(m, "agent-2");
  EXPECT_EQ(r.covariance, m.covariance);
  ASSERT_EQ(r.targets.size(), 2u);
  EXPECT_EQ(r.targets[1].agent_id, 2u);
  EXPECT_EQ(r.targets[1].position, Vec3(2, 2, 0));
  EXPECT_EQ(r.filter, "hinf");
}

TEST(DdsRoundTrip, EventsStatesSwitchesReportsAndClock) {
  msg::Event e;
  e.source_id = 1;
  e.seq = 2;
  e.kind = "fault_injected";
  e.component = "launcher";
  e.detail = R"({"kind":"kill"})";
  EXPECT_EQ(roundtrip(e, "agent-0").detail, e.detail);

  msg::GroupState g;
  g.group_id = 9;
  g.members = {1, 2, 3};
  g.estimator_id = 1;
  g.change = "formed";
  EXPECT_EQ(roundtrip(g, "agent-2").members, g.members);

  msg::SwitchRequest s;
  s.agent_id = 1;
  s.to = msg::Mode::Cooperative;
  s.n_min = 3;
  s.reason = "razumikhin";
  EXPECT_EQ(roundtrip(s, "agent-1").n_min, 3u);

  msg::PublisherReport pr;
  pr.process = "agent-1";
  pr.counts = {{"swarm/pose", 10, 20, 0}};
  const auto prr = roundtrip(pr, "agent-1");
  ASSERT_EQ(prr.counts.size(), 1u);
  EXPECT_EQ(prr.counts[0].received, 20u);

  msg::Clock c;
  c.step = 17;
  c.stop = true;
  c.dt = 0.1;
  c.reason = "converged";
  EXPECT_EQ(roundtrip(c, "field_service").reason, "converged");

  msg::TargetState t;
  t.target_id = 1;
  t.velocity = Vec3(0.1, 0, 0);
  EXPECT_EQ(roundtrip(t, "field_service").velocity, t.velocity);

  msg::Measurement m;
  m.agent_id = 2;
  m.value = 1.5;
  m.noise_variance = 0.25;
  EXPECT_EQ(roundtrip(m, "agent-2").noise_variance, 0.25);
}
