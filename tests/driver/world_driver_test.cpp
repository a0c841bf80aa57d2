// The world's step driver in lock-step, fed by hand: fault holds (a step with a fault planned by
// step is over once the launcher says it acted on it) and the steps they come from.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "swarm/driver/world_driver.hpp"
#include "swarm/faults/schedule.hpp"
#include "swarm/scenario/scenario.hpp"

using namespace swarm;

namespace {

// Replies go out at once; clocks and events are recorded.
struct Port : driver::WorldPort {
  driver::WorldDriver* d = nullptr;
  std::vector<msg::Clock> clocks;
  std::vector<msg::Event> events;
  void publish_clock(const msg::Clock& c) override { clocks.push_back(c); }
  void send_reading(const msg::Reading& r, double) override { d->reading_sent(r); }
  void publish_target(const msg::TargetState&) override {}
  void publish_event(const msg::Event& e) override { events.push_back(e); }
  double world_time_s() override { return 0.0; }
};

// One agent in the bowl, stepping wherever the world lets it; faults planned at `holds`.
struct OneAgentWorld {
  scenario::Scenario s = scenario::load_scenario_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/bowl.yaml");
  field::World world{s.world, s.seed};
  mission::Referee referee{s.stop, world.field()};
  Port port;
  driver::WorldDriver d;
  explicit OneAgentWorld(std::vector<msg::Step> holds)
      : d(world, referee, {1, true, s.clock.dt, 5.0, std::move(holds)}, port) {
    port.d = &d;
    pose(0, 0.0);
    d.begin(0.0);
  }
  void pose(msg::Step k, double now_s) {
    msg::Pose p;
    p.agent_id = 0;
    p.step = k;
    p.position = Vec3(1.0, 1.0, 0.0);
    d.on_pose(p, now_s);
  }
  // Poses every step the clock has announced, polling at `now_s`.
  void run_to(double now_s) {
    for (int i = 0; i < 10; ++i) {
      d.poll(now_s);
      if (d.step() > 0 && d.answered(0) <= d.step()) pose(d.step(), now_s);
    }
  }
};

bool has_event(const Port& p, const std::string& kind) {
  for (const auto& e : p.events)
    if (e.kind == kind) return true;
  return false;
}

}  // namespace

TEST(FaultHolds, AreThePlannedStepsAndTheEndsOfWindowsGivenInSteps) {
  faults::Fault kill;
  kill.kind = faults::Kind::Kill;
  kill.at_step = 20;
  faults::Fault partition;
  partition.kind = faults::Kind::Partition;
  partition.at_step = 5;
  partition.steps = 10;
  faults::Fault by_time;
  by_time.kind = faults::Kind::Pause;
  by_time.at_time_s = 1.0;
  EXPECT_EQ(faults::step_holds({kill, partition, by_time}), (std::vector<msg::Step>{5, 15, 20}));
}

// The world does not pass a held step, however long the launcher takes, until it is released.
TEST(WorldDriverFaultHolds, AHeldStepIsOverOnlyOnceReleased) {
  OneAgentWorld w({3});
  w.run_to(0.1);
  EXPECT_EQ(w.d.step(), 3u);
  w.run_to(2.0);
  EXPECT_EQ(w.d.step(), 3u) << "the world passed the held step";
  w.d.release(3);
  w.run_to(2.1);
  EXPECT_GT(w.d.step(), 3u);
  EXPECT_FALSE(has_event(w.port, "fault_hold_timeout"));
}

// Two faults at one step: both must be released.
TEST(WorldDriverFaultHolds, EveryFaultAtAStepIsWaitedFor) {
  OneAgentWorld w({2, 2});
  w.run_to(0.1);
  w.d.release(2);
  w.run_to(0.2);
  EXPECT_EQ(w.d.step(), 2u);
  w.d.release(2);
  w.run_to(0.3);
  EXPECT_GT(w.d.step(), 2u);
}

// No launcher (a field service started by hand): the hold gives up after the step timeout, and
// says so.
TEST(WorldDriverFaultHolds, AHoldNobodyReleasesEndsAfterTheStepTimeoutWithAnEvent) {
  OneAgentWorld w({1});
  w.run_to(0.1);
  EXPECT_EQ(w.d.step(), 1u);
  w.run_to(5.2);
  EXPECT_GT(w.d.step(), 1u);
  EXPECT_TRUE(has_event(w.port, "fault_hold_timeout"));
}
