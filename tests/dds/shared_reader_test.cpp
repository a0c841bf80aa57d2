// dds::Sharing::pack: the readers of one topic on a pack's views share one DDS reader, and each
// view still gets what a reader of its own would (every sample, its own ingress check, the
// topic's depth, a transient-local history when it comes late).
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "dds_test_support.hpp"
#include "swarm/dds/listener.hpp"
#include "swarm/dds/topics.hpp"

using namespace swarm;
using namespace std::chrono_literals;

namespace {
// A run of 8 agents: the ingress checks bound the agent ids.
dds::ParticipantOptions as(const std::string& identity) { return dds_test::as(identity, 8); }

template <typename Cond>
bool eventually(Cond c) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!c() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(2ms);
  return c();
}

msg::GroupMessage message(msg::AgentId sender, std::uint64_t counter) {
  msg::GroupMessage m;
  m.sender = sender;
  m.seq = counter;  // incarnation 0
  m.kind = msg::GroupMsgKind::Request;
  m.request_id = (static_cast<std::uint64_t>(sender) << 32) | counter;
  m.n_min = 3;
  return m;
}

msg::Pose presence(msg::AgentId id, msg::Step step) {
  msg::Pose p;
  p.agent_id = id;
  p.step = step;
  p.position = Vec3(1.0, 2.0, 0.0);
  return p;
}

// One view of a pack: its participant view, a wait set, and a reader of M on topic T.
template <typename M, typename T = dds::Topic<M>>
struct View {
  View(dds::Participant& host, const std::string& identity)
      : p(host, as(identity)), reader(p, std::string{}, dds::History::Topic, dds::Sharing::pack), ws(p) {
    ws.attach(reader);
  }
  // Waits on the view's wait set until `n` samples have been taken (or 10 s).
  std::vector<dds::Sample<M>> take_until(std::size_t n) {
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (got.size() < n && std::chrono::steady_clock::now() < deadline) {
      ws.wait(50ms);
      for (auto& s : reader.take()) got.push_back(std::move(s));
    }
    return got;
  }
  dds::Participant p;
  dds::Reader<M, T> reader;
  dds::WaitSet ws;
  std::vector<dds::Sample<M>> got;
};
}  // namespace

TEST(PackSharedReader, APeersWriterMatchesOneReaderPerPackAndEveryViewTakesEverySampleInOrder) {
  dds::Participant host(as("agent-0"));
  View<msg::GroupMessage> a(host, "agent-0"), b(host, "agent-1"), c(host, "agent-2");
  EXPECT_EQ(a.reader.get(), b.reader.get());
  EXPECT_NE(a.reader.shared_guard(), b.reader.shared_guard());
  dds::Participant peer(as("agent-3"));
  dds::Writer<msg::GroupMessage> w(peer);
  ASSERT_TRUE(eventually([&] { return w.matched_readers() >= 1 && a.reader.matched_writers() >= 1; }));
  for (std::uint64_t k = 1; k <= 5; ++k) w.write(message(3, k));
  for (auto* v : {&a, &b, &c}) {
    const auto got = v->take_until(5);
    ASSERT_EQ(got.size(), 5u);
    for (std::uint64_t k = 1; k <= 5; ++k) EXPECT_EQ(got[k - 1].data.seq, k);
    EXPECT_EQ(v->reader.received(), 5u);
  }
  // Three agents' readers, one match on the writer's side.
  EXPECT_EQ(w.matched_readers(), 1u);
}

TEST(PackSharedReader, EachViewChecksItsSamplesWithItsOwnIngressGate) {
  dds::Participant host(as("agent-0"));
  View<msg::GroupMessage> a(host, "agent-0"), b(host, "agent-1");
  dds::Participant peer(as("agent-3"));
  dds::Writer<msg::GroupMessage> w(peer);
  ASSERT_TRUE(eventually([&] { return w.matched_readers() >= 1 && a.reader.matched_writers() >= 1; }));
  w.write(message(3, 1));
  w.write(message(5, 1));  // agent 3's writer speaking for agent 5: forged
  w.write(message(3, 2));
  for (auto* v : {&a, &b}) {
    const auto got = v->take_until(2);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].data.sender, 3u);
    EXPECT_EQ(got[1].data.seq, 2u);
    EXPECT_TRUE(eventually([&] { return v->reader.rejected() == 1; }));
    EXPECT_EQ(v->p.ingress().rejected(), 1u);
  }
  EXPECT_EQ(host.ingress().rejected(), 0u);
}

// A view that takes after the writer has gone still knows who wrote the sample: the shared
// reader learnt it while the writer was matched.
TEST(PackSharedReader, AViewThatTakesAfterTheWriterLeftStillAcceptsItsSample) {
  dds::Participant host(as("agent-0"));
  View<msg::GroupMessage> a(host, "agent-0"), b(host, "agent-1");
  {
    dds::Participant peer(as("agent-3"));
    dds::Writer<msg::GroupMessage> w(peer);
    ASSERT_TRUE(eventually([&] { return w.matched_readers() >= 1 && a.reader.matched_writers() >= 1; }));
    w.write(message(3, 1));
    ASSERT_EQ(a.take_until(1).size(), 1u);
    ASSERT_EQ(dds_wait_for_acks(w.get(), DDS_SECS(10)), DDS_RETCODE_OK);
  }
  ASSERT_TRUE(eventually([&] { return a.reader.matched_writers() == 0; }));
  std::vector<dds::Sample<msg::GroupMessage>> data;
  for (auto& s : b.take_until(1))
    if (s.valid) data.push_back(s);
  ASSERT_EQ(data.size(), 1u);
  EXPECT_EQ(data[0].data.sender, 3u);
  EXPECT_EQ(b.reader.rejected(), 0u);
}

// swarm/presence is transient-local, KEEP_LAST(1): a view that has not taken holds only the
// newest sample of each agent, and a view created later gets that newest sample too.
TEST(PackSharedReader, AViewKeepsTheTopicsDepthPerInstanceAndALateViewGetsTheHistory) {
  dds::Participant host(as("agent-0"));
  using Presence = View<msg::Pose, dds::PresenceTopic>;
  Presence a(host, "agent-0"), b(host, "agent-1");
  dds::Participant peer(as("agent-3"));
  dds::Writer<msg::Pose, dds::PresenceTopic> w(peer);
  ASSERT_TRUE(eventually([&] { return w.matched_readers() >= 1 && a.reader.matched_writers() >= 1; }));
  for (msg::Step k = 1; k <= 5; ++k) w.write(presence(3, k));
  ASSERT_TRUE(eventually([&] {
    for (auto& s : a.reader.take()) a.got.push_back(s);
    return !a.got.empty() && a.got.back().data.step == 5;
  }));
  // The delivery that gave `a` step 5 has reached every view once a new view has been added
  // (the shared reader hands a batch to all its views under the lock that adding one takes).
  Presence late(host, "agent-2");
  for (auto* v : {&b, &late}) {
    const auto got = v->reader.take();
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].data.step, 5u);
  }
}

TEST(PackSharedReader, AReaderOnAParticipantOfItsOwnIsNotShared) {
  dds::Participant p(as("agent-0"));
  dds::Reader<msg::GroupMessage> a(p, std::string{}, dds::History::Topic, dds::Sharing::pack);
  dds::Reader<msg::GroupMessage> b(p, std::string{}, dds::History::Topic, dds::Sharing::pack);
  EXPECT_NE(a.get(), b.get());
  EXPECT_EQ(a.shared_guard(), 0);
}

// The world's samples go to an agent's DataListener; a shared reader's views wait on wait sets,
// so attaching one to a listener is a programming error, said at once.
TEST(PackSharedReader, ADataListenerRefusesAPacksSharedReader) {
  dds::Participant host(as("agent-0"));
  View<msg::GroupMessage> a(host, "agent-0");
  dds::DataListener listener([](dds_entity_t) {});
  EXPECT_THROW(listener.attach(a.reader), std::logic_error);
  dds::Reader<msg::GroupMessage> own(a.p);
  EXPECT_NO_THROW(listener.attach(own));
}
