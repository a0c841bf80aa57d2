// dds::DataListener: samples taken in the thread that delivered them, answered from there.
#include "swarm/dds/listener.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "dds_test_support.hpp"
#include "swarm/dds/topics.hpp"

using namespace swarm;
using namespace std::chrono_literals;

namespace {
using dds_test::as;

template <typename W, typename R>
bool matched(const W& w, const R& r) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while ((w.matched_readers() == 0 || r.matched_writers() == 0) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(2ms);
  return w.matched_readers() > 0 && r.matched_writers() > 0;
}

msg::Pose pose(msg::Step k) {
  msg::Pose p;
  p.agent_id = 0;
  p.step = k;
  p.position = Vec3(0.0, 0.0, 0.0);
  return p;
}
}  // namespace

// The field service's pattern: a pose arrives, the listener's callback takes it and writes the
// reading from the receiving thread; the other side sees every reading, in order.
TEST(DdsDataListener, AnswersEverySampleFromItsCallbackInOrder) {
  dds::Participant world(as("field_service")), agent(as("agent-0"));
  dds::Reader<msg::Pose> poses(world);
  dds::Writer<msg::Reading> replies(world, dds::agent_partition(0));
  dds::Writer<msg::Pose> ask(agent);
  dds::Reader<msg::Reading> answers(agent, dds::agent_partition(0));
  ASSERT_TRUE(matched(ask, poses));
  ASSERT_TRUE(matched(replies, answers));
  std::atomic<int> callbacks{0};
  dds::DataListener listener([&](dds_entity_t reader) {
    EXPECT_EQ(reader, poses.get());
    ++callbacks;
    for (auto& s : poses.take()) {
      if (!s.valid) continue;
      msg::Reading r;
      r.agent_id = s.data.agent_id;
      r.step = s.data.step;
      r.deliver_step = s.data.step;
      r.value = static_cast<double>(s.data.step) * 2.0;
      replies.write(r);
    }
  });
  listener.attach(poses);
  dds::WaitSet ws(agent);
  ws.attach(answers);
  constexpr int kSteps = 200;
  std::vector<msg::Step> got;
  for (int k = 0; k < kSteps; ++k) {
    ask.write(pose(static_cast<msg::Step>(k)));
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    bool answered = false;
    while (!answered && std::chrono::steady_clock::now() < deadline) {
      ws.wait(100ms);
      for (auto& s : answers.take())
        if (s.valid) {
          got.push_back(s.data.step);
          EXPECT_EQ(s.data.value, static_cast<double>(s.data.step) * 2.0);
          answered = s.data.step == static_cast<msg::Step>(k);
        }
    }
    ASSERT_TRUE(answered) << "no reading for step " << k
                          << " within 5 s (poses rejected: " << world.ingress().rejected()
                          << ", readings rejected: " << agent.ingress().rejected()
                          << ", callbacks: " << callbacks.load() << ")";
  }
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kSteps));
  for (int k = 0; k < kSteps; ++k) EXPECT_EQ(got[k], static_cast<msg::Step>(k));
  EXPECT_GE(callbacks.load(), 1);
  listener.detach();
  EXPECT_EQ(listener.attached(), 0u);
}

// After detach no callback runs: a later sample stays in the reader for its owner to take.
TEST(DdsDataListener, AfterDetachNoCallbackRunsAndTheSampleWaitsInTheReader) {
  dds::Participant world(as("field_service")), agent(as("agent-0"));
  dds::Reader<msg::Pose> poses(world);
  dds::Writer<msg::Pose> ask(agent);
  ASSERT_TRUE(matched(ask, poses));
  std::atomic<int> callbacks{0};
  std::atomic<int> taken{0};
  dds::DataListener listener([&](dds_entity_t) {
    ++callbacks;
    for (auto& s : poses.take()) taken += s.valid ? 1 : 0;
  });
  listener.attach(poses);
  ask.write(pose(1));
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (taken.load() == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(1ms);
  ASSERT_EQ(taken.load(), 1);
  listener.detach();
  listener.detach();  // idempotent
  const int before = callbacks.load();
  ask.write(pose(2));
  dds::WaitSet ws(world);
  ws.attach(poses);
  std::vector<msg::Step> later;
  while (later.empty() && std::chrono::steady_clock::now() < deadline + 5s) {
    ws.wait(100ms);
    for (auto& s : poses.take())
      if (s.valid) later.push_back(s.data.step);
  }
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0], 2u);
  EXPECT_EQ(callbacks.load(), before);
  EXPECT_EQ(taken.load(), 1);
}

// A write by a thread that holds the listener's lock can deliver to one of the listener's own
// readers inside the write (Cyclone delivers to a local reader at once): that callback runs after
// the holder lets go, not inside the write (where it would deadlock on the lock, or run in the
// middle of the holder's own work).
TEST(DdsDataListener, ASampleDeliveredInsideTheHoldersOwnWriteIsHandledWhenItLetsGo) {
  dds::Participant p(as("field_service"));
  dds::Reader<msg::Event> events(p);
  dds::Writer<msg::Event> writer(p);
  ASSERT_TRUE(matched(writer, events));
  std::vector<std::uint64_t> seen;
  bool in_write = false;
  bool ran_inside_write = false;
  dds::DataListener listener([&](dds_entity_t) {
    ran_inside_write = ran_inside_write || in_write;
    for (auto& s : events.take()) {
      if (!s.valid) continue;
      seen.push_back(s.data.seq);
      // The callback's own write delivers to its own reader: deferred too.
      if (s.data.seq < 5) {
        msg::Event e = s.data;
        ++e.seq;
        in_write = true;
        writer.write(e);
        in_write = false;
      }
    }
  });
  listener.attach(events);
  {
    std::unique_lock<dds::DataListener::Lock> l(listener.lock());
    msg::Event e;
    e.kind = "probe";
    e.component = "field_service";
    e.seq = 1;
    in_write = true;
    writer.write(e);
    in_write = false;
    EXPECT_TRUE(seen.empty()) << "the callback ran inside the holder's write";
  }
  // The deferred callbacks ran when the lock was let go, one after another (in this thread: Cyclone
  // delivers to a local reader inside the write).
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  for (;;) {
    std::unique_lock<dds::DataListener::Lock> l(listener.lock());
    if (seen.size() >= 5u || std::chrono::steady_clock::now() > deadline) break;
    l.unlock();
    std::this_thread::sleep_for(1ms);
  }
  std::unique_lock<dds::DataListener::Lock> l(listener.lock());
  EXPECT_FALSE(ran_inside_write);
  ASSERT_EQ(seen.size(), 5u);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i + 1);
  l.unlock();
  listener.detach();
}
