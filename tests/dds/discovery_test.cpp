// dds::observers_status: which outside participants are ready for one of our processes' writers
// (the observers' start-up gates of the world and of every agent, docs/INTEROP.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <thread>

#include "dds_test_support.hpp"
#include "swarm/dds/discovery.hpp"
#include "swarm/dds/topics.hpp"

using namespace swarm;
using namespace std::chrono_literals;

namespace {
using dds_test::as;

// Measurements asked for as transient-local: no volatile writer (ours) can match such a reader.
struct DurableMeasurements {
  static constexpr const char* name = "swarm/measurement";
  static const dds_qos_t* qos() {
    static dds_qos_t* q = [] {
      dds_qos_t* x = dds_create_qos();
      dds_qset_reliability(x, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(x, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(x, DDS_HISTORY_KEEP_ALL, 0);
      return x;
    }();
    return q;
  }
};

// Polls discovery until `done` holds for the status (or 10 s pass); returns the last status.
dds::ObserversStatus status_when(dds::DomainDiscovery& d, const std::vector<dds::ObservedWriter>& ours,
                                 const std::function<bool(const dds::ObserversStatus&)>& done) {
  dds::ObserversStatus st;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline) {
    d.update();
    st = dds::observers_status(d, ours, "agent 0");
    if (done(st)) break;
    std::this_thread::sleep_for(10ms);
  }
  return st;
}
}  // namespace

TEST(ObserversStatus, AnOutsideReaderOfPosesIsReadyOnceEveryOneOfOurWritersOfItsTopicsMatchesIt) {
  dds::Participant ours(as("agent-0")), outside(dds::ParticipantOptions{});
  dds::Writer<msg::Pose> poses(ours);
  dds::Writer<msg::Measurement> measurements(ours);
  dds::Reader<msg::Pose> pose_reader(outside);
  dds::Reader<msg::Measurement> measurement_reader(outside);
  dds::DomainDiscovery d(ours.get());
  const std::vector<dds::ObservedWriter> w = {{dds::Topic<msg::Pose>::name, "", poses.get()},
                                              {dds::Topic<msg::Measurement>::name, "", measurements.get()}};
  const auto st = status_when(d, w, [](const dds::ObserversStatus& s) { return s.ready.size() == 1; });
  ASSERT_EQ(st.ready.size(), 1u);
  EXPECT_TRUE(st.not_ready.empty());
}

TEST(ObserversStatus, AnOutsideReaderThatOurWriterCannotMatchIsNamedWithItsTopicAndWhoseWriter) {
  dds::Participant ours(as("agent-0")), outside(dds::ParticipantOptions{});
  dds::Writer<msg::Pose> poses(ours);
  dds::Writer<msg::Measurement> measurements(ours);
  dds::Reader<msg::Pose> pose_reader(outside);
  dds::Reader<msg::Measurement, DurableMeasurements> measurement_reader(outside);
  dds::DomainDiscovery d(ours.get());
  const std::vector<dds::ObservedWriter> w = {{dds::Topic<msg::Pose>::name, "", poses.get()},
                                              {dds::Topic<msg::Measurement>::name, "", measurements.get()}};
  // Both of its readers discovered (its pose reader matched), its measurement reader never is.
  const auto st = status_when(d, w, [&](const dds::ObserversStatus& s) {
    return d.readers().size() >= 2 && !s.not_ready.empty() &&
           s.not_ready.begin()->second.find("swarm/pose") == std::string::npos;
  });
  ASSERT_EQ(st.not_ready.size(), 1u);
  EXPECT_TRUE(st.ready.empty());
  EXPECT_EQ(st.not_ready.begin()->second, "its reader of swarm/measurement is not matched by agent 0's writer");
}

TEST(ObserversStatus, AParticipantWithoutAReliablePoseReaderIsNotReadyAndOneOfTheRunIsNoObserver) {
  dds::Participant ours(as("agent-0")), outside(dds::ParticipantOptions{}), recorder(as("recorder"));
  dds::Writer<msg::Pose> poses(ours);
  dds::Reader<msg::Clock> clock_only(outside);
  dds::Reader<msg::Pose> recorder_poses(recorder);
  dds::DomainDiscovery d(ours.get());
  const std::vector<dds::ObservedWriter> w = {{dds::Topic<msg::Pose>::name, "", poses.get()}};
  const auto st = status_when(d, w, [&](const dds::ObserversStatus& s) {
    const bool recorder_seen = std::any_of(d.readers().begin(), d.readers().end(),
                                           [](const auto& r) { return r.second.identity == "recorder"; });
    return recorder_seen && !s.not_ready.empty();
  });
  EXPECT_TRUE(st.ready.empty());  // the recorder reads poses, but is one of the run's processes
  ASSERT_EQ(st.not_ready.size(), 1u);
  EXPECT_EQ(st.not_ready.begin()->second, "no reliable reader of swarm/pose in the default partition");
}

TEST(RunIdentity, NamesTheRunsProcessesAndNothingElse) {
  for (const char* id : {"agent-0", "agent-127", "coordinator-1", "field_service", "recorder", "launcher"})
    EXPECT_TRUE(dds::is_run_identity(id)) << id;
  for (const char* id : {"", "agent-", "agent-x", "agent-01", "tool-fastdds", "tool", "Recorder"})
    EXPECT_FALSE(dds::is_run_identity(id)) << id;
}
