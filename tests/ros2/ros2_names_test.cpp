// ROS 2 naming without a run: the names, the descriptors' type names, the scenario key, and the
// conversions the standard mirrors make (dds/ros2_mirror.hpp).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "swarm/dds/ros2_mirror.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm_ros2.h"

using namespace swarm;
using namespace std::chrono_literals;

namespace {
// A DDS domain of this test process's own.
const runtime::DomainLease kDomain;

// m written by a participant of naming `w` (as `identity`), read by one of naming `r`: the
// sample, or nothing within `wait`.
template <typename M>
std::optional<M> across(const M& m, const std::string& identity, dds::Naming w, dds::Naming r,
                        std::chrono::milliseconds wait = 5000ms) {
  dds::ParticipantOptions wo;
  wo.domain = kDomain.domain();
  wo.identity = identity;
  wo.naming = w;
  dds::ParticipantOptions ro = wo;
  ro.identity = "tool-test";
  ro.naming = r;
  dds::Participant pw(wo), pr(ro);
  dds::Reader<M> reader(pr);
  dds::Writer<M> writer(pw);
  const auto deadline = std::chrono::steady_clock::now() + wait;
  // Both sides matched: two participants discover each other on their own, and a volatile reader
  // that matches the writer after the write never gets the sample.
  const auto reader_matched = [&] {
    dds_subscription_matched_status_t st{};
    return dds_get_subscription_matched_status(reader.get(), &st) == DDS_RETCODE_OK && st.current_count > 0;
  };
  while ((writer.matched_readers() == 0 || !reader_matched()) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  writer.write(m);
  dds::WaitSet ws(pr);
  ws.attach(reader);
  while (std::chrono::steady_clock::now() < deadline) {
    ws.wait(50ms);
    for (auto& s : reader.take())
      if (s.valid) return s.data;
  }
  return std::nullopt;
}

template <typename M>
std::string type_name(dds::Naming n) {
  return dds::Wire<M>::descriptor(n)->m_typename;
}

std::string scenario_with(const std::string& extra) {
  std::ifstream f(std::string(SWARM_SOURCE_DIR) + "/scenarios/bowl.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return yaml + "\n" + extra;
}
}  // namespace

TEST(Ros2Names, Ros2NamingPrefixesTopicsWithRtAndTheSwarmNamingKeepsThem) {
  EXPECT_EQ(dds::dds_topic_name("swarm/pose", dds::Naming::ros2), "rt/swarm/pose");
  EXPECT_EQ(dds::dds_topic_name("swarm/group/estimate", dds::Naming::ros2), "rt/swarm/group/estimate");
  EXPECT_EQ(dds::dds_topic_name("swarm/pose", dds::Naming::swarm), "swarm/pose");
  EXPECT_EQ(dds::swarm_topic_name("rt/swarm/reading"), "swarm/reading");
  EXPECT_EQ(dds::swarm_topic_name("swarm/reading"), "swarm/reading");
  EXPECT_EQ(dds::swarm_topic_name("rtx/swarm/reading"), "rtx/swarm/reading");
}

TEST(Ros2Names, EveryTopicTypeHasRos2sTypeNameUnderRos2Naming) {
  EXPECT_EQ(type_name<msg::Pose>(dds::Naming::ros2), "swarm_msgs::msg::dds_::Pose_");
  EXPECT_EQ(type_name<msg::Reading>(dds::Naming::ros2), "swarm_msgs::msg::dds_::Reading_");
  EXPECT_EQ(type_name<msg::Measurement>(dds::Naming::ros2), "swarm_msgs::msg::dds_::Measurement_");
  EXPECT_EQ(type_name<msg::Clock>(dds::Naming::ros2), "swarm_msgs::msg::dds_::Clock_");
  EXPECT_EQ(type_name<msg::GroupMessage>(dds::Naming::ros2), "swarm_msgs::msg::dds_::GroupMessage_");
  EXPECT_EQ(type_name<msg::GroupState>(dds::Naming::ros2), "swarm_msgs::msg::dds_::GroupState_");
  EXPECT_EQ(type_name<msg::GroupEstimate>(dds::Naming::ros2), "swarm_msgs::msg::dds_::GroupEstimate_");
  EXPECT_EQ(type_name<msg::SwitchRequest>(dds::Naming::ros2), "swarm_msgs::msg::dds_::SwitchRequest_");
  EXPECT_EQ(type_name<msg::Event>(dds::Naming::ros2), "swarm_msgs::msg::dds_::Event_");
  EXPECT_EQ(type_name<msg::TargetState>(dds::Naming::ros2), "swarm_msgs::msg::dds_::TargetState_");
  EXPECT_EQ(type_name<msg::PublisherReport>(dds::Naming::ros2), "swarm_msgs::msg::dds_::PublisherReport_");
  EXPECT_EQ(type_name<msg::Pose>(dds::Naming::swarm), "swarm::msg::Pose");
}

TEST(Ros2Names, BothNamingsDescribeTheSameSampleLayoutAndKeys) {
  // The layouts are checked member by member at compile time (swarm_ros2_layout.hpp); the
  // descriptors must also agree on the sample size, the key and the flags.
  const auto same = [](const dds_topic_descriptor_t* a, const dds_topic_descriptor_t* b) {
    EXPECT_EQ(a->m_size, b->m_size) << a->m_typename;
    EXPECT_EQ(a->m_align, b->m_align) << a->m_typename;
    EXPECT_EQ(a->m_nkeys, b->m_nkeys) << a->m_typename;
    EXPECT_EQ(a->m_flagset & DDS_TOPIC_FIXED_KEY, b->m_flagset & DDS_TOPIC_FIXED_KEY) << a->m_typename;
  };
  same(dds::Wire<msg::Pose>::descriptor(dds::Naming::swarm), dds::Wire<msg::Pose>::descriptor(dds::Naming::ros2));
  same(dds::Wire<msg::GroupEstimate>::descriptor(dds::Naming::swarm),
       dds::Wire<msg::GroupEstimate>::descriptor(dds::Naming::ros2));
  same(dds::Wire<msg::PublisherReport>::descriptor(dds::Naming::swarm),
       dds::Wire<msg::PublisherReport>::descriptor(dds::Naming::ros2));
  EXPECT_EQ(dds::Wire<msg::Pose>::descriptor(dds::Naming::ros2)->m_nkeys, 1u);
}

TEST(Ros2Names, SamplesWithSequencesAndStringsCrossTheWireUnderRos2NamesUnchanged) {
  msg::GroupEstimate e;
  e.group_id = 5;
  e.step = 10;
  e.estimator_id = 2;
  e.center = Vec3(1, 2, 0);
  e.gradient = Vec3(0.5, -0.5, 0);
  e.state = {3.5, 0.5, -0.5};
  e.covariance = {1, 0, 0, 0, 2, 0, 0, 0, 3};
  e.targets = {{1, Vec3(1, 1, 0)}, {2, Vec3(2, 2, 0)}};
  e.filter = "hinf";
  const auto r = across(e, "agent-2", dds::Naming::ros2, dds::Naming::ros2);
  ASSERT_TRUE(r) << "no GroupEstimate under ROS 2 names";
  EXPECT_EQ(r->covariance, e.covariance);
  ASSERT_EQ(r->targets.size(), 2u);
  EXPECT_EQ(r->targets[1].position, Vec3(2, 2, 0));
  EXPECT_EQ(r->filter, "hinf");

  msg::SwitchRequest s;  // `from` and `to` are from_mode and to_mode in ROS 2's layout
  s.agent_id = 1;
  s.from = msg::Mode::Individual;
  s.to = msg::Mode::Cooperative;
  s.reason = "razumikhin";
  const auto rs = across(s, "agent-1", dds::Naming::ros2, dds::Naming::ros2);
  ASSERT_TRUE(rs);
  EXPECT_EQ(rs->from, msg::Mode::Individual);
  EXPECT_EQ(rs->to, msg::Mode::Cooperative);
  EXPECT_EQ(rs->reason, "razumikhin");
}

TEST(Ros2Names, AReaderOfTheOtherNamingGetsNothing) {
  msg::Pose p;
  p.agent_id = 0;
  EXPECT_FALSE(across(p, "agent-0", dds::Naming::ros2, dds::Naming::swarm, 1000ms));
  EXPECT_FALSE(across(p, "agent-0", dds::Naming::swarm, dds::Naming::ros2, 1000ms));
  EXPECT_TRUE(across(p, "agent-0", dds::Naming::swarm, dds::Naming::swarm));
}

TEST(Ros2Names, TheScenarioKeyChoosesTheNamingAndRejectsAnUnknownOne) {
  EXPECT_EQ(scenario::parse_scenario(scenario_with(""), "bowl.yaml").dds.naming, scenario::DdsNaming::swarm);
  EXPECT_EQ(scenario::parse_scenario(scenario_with("dds: {naming: ros2}\n"), "bowl.yaml").dds.naming,
            scenario::DdsNaming::ros2);
  EXPECT_EQ(scenario::parse_scenario(scenario_with(""), "bowl.yaml", {scenario::parse_override("dds.naming=ros2")})
                .dds.naming,
            scenario::DdsNaming::ros2);
  try {
    scenario::parse_scenario(scenario_with("dds: {naming: ros1}\n"), "bowl.yaml");
    FAIL() << "naming ros1 was accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("dds.naming"), std::string::npos) << e.what();
  }
  EXPECT_THROW(scenario::parse_scenario(scenario_with("dds: {names: ros2}\n"), "bowl.yaml"), scenario::ScenarioError);
}

TEST(Ros2Names, ARunPlanShowsTheNamingAndRefusesRos2NamingInSecureMode) {
  launcher::RunOptions opts;
  opts.scenario = std::string(SWARM_SOURCE_DIR) + "/scenarios/bowl.yaml";
  EXPECT_EQ(launcher::plan_json(launcher::plan_run(opts))["dds_naming"], "swarm");
  opts.sets = {"dds.naming=ros2"};  // what swarm run --ros2 adds
  EXPECT_EQ(launcher::plan_json(launcher::plan_run(opts))["dds_naming"], "ros2");
  EXPECT_NE(launcher::format_plan(launcher::plan_run(opts)).find("DDS naming: ros2"), std::string::npos);
  opts.secure = true;
  try {
    (void)launcher::plan_run(opts);
    FAIL() << "--ros2 --secure was accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("plain mode"), std::string::npos) << e.what();
  }
}

TEST(Ros2Mirror, StampsAreSecondsAndNanosecondsThatGiveTheTimeBack) {
  for (const double t : {0.0, 0.1, 1.0, 12.3, 59.9999999999, 1234.5678}) {
    const dds::Ros2Time s = dds::ros2_time(t);
    EXPECT_LT(s.nanosec, 1000000000u) << t;
    EXPECT_NEAR(dds::ros2_seconds(s), t, 1e-9) << t;
  }
  EXPECT_EQ(dds::ros2_time(2.5).sec, 2);
  EXPECT_EQ(dds::ros2_time(2.5).nanosec, 500000000u);
}

TEST(Ros2Mirror, AYawBecomesARotationAboutZ) {
  const auto q = dds::yaw_quaternion(M_PI / 2);
  EXPECT_DOUBLE_EQ(q[0], 0.0);
  EXPECT_DOUBLE_EQ(q[1], 0.0);
  EXPECT_NEAR(q[2], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q[3], std::sqrt(0.5), 1e-15);
}

TEST(Ros2Mirror, AnEstimatesYawVarianceIsItsGradientsCovarianceThroughTheGradientsAngle) {
  msg::GroupEstimate e;
  e.gradient = Vec3(2.0, 0.0, 0.0);
  e.state = {5.0, 2.0, 0.0};
  // P over [z, g_x, g_y]: var(g_y) = 0.04 alone moves the angle (d theta / d g_y = 1 / |g| = 0.5).
  e.covariance = {1.0, 0.0, 0.0, 0.0, 0.09, 0.0, 0.0, 0.0, 0.04};
  const auto c = dds::estimate_covariance(e);
  EXPECT_NEAR(c[35], 0.25 * 0.04, 1e-15);
  for (int i = 0; i < 35; ++i) EXPECT_EQ(c[i], 0.0) << i;
  e.state.resize(10);  // not [z, grad z] (a level-surface filter): unknown
  e.covariance.assign(100, 1.0);
  EXPECT_EQ(dds::estimate_covariance(e)[35], 0.0);
}
