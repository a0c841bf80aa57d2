#pragma once
// The launcher's view of a running swarm over DDS: last poses, the clock, events, groups,
// switches, and the invariants it can check live.
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "swarm/dds/ros2_mirror.hpp"
#include "swarm/dds/topics.hpp"

namespace swarm::launcher {

struct GroupRecord {
  msg::GroupId id = 0;
  std::vector<msg::AgentId> members;
  std::uint32_t n_min = 0;
  msg::Step formed_step = 0;
  std::optional<msg::Step> dissolved_step;
  std::vector<std::string> changes;  // "formed at 12", "member_lost at 40: ...", ...
};

class Observer {
 public:
  // A participant of its own, in the run's domain with the run's configuration.
  explicit Observer(const dds::ParticipantOptions& p);
  // Waits `timeout` (a stop or a writer's match cuts it short; samples do not) and takes everything
  // that has arrived.
  void poll(std::chrono::milliseconds timeout);
  // With ROS 2 naming: also mirror poses, readings and estimates into ROS 2's standard messages
  // (dds::Ros2Mirror), at every poll. The launcher does it because nothing of the run waits for
  // it: the world's steps, the agents and the recorder are not slowed by the mirror's writes.
  void mirror_ros2(std::uint32_t agents, double dt, std::function<double(const msg::Reading&)> reading_variance) {
    mirror_ = std::make_unique<dds::Ros2Mirror>(participant_, agents, dt, std::move(reading_variance));
  }
  const dds::Ros2Mirror* mirror() const { return mirror_.get(); }
  // Its DDS participant (the fault injector publishes its events on it).
  dds::Participant& participant() { return participant_; }

  msg::Step step() const { return clock_step_; }
  bool stopped() const { return stopped_; }
  const std::string& stop_reason() const { return stop_reason_; }
  const std::map<msg::AgentId, msg::Pose>& poses() const { return poses_; }
  const std::map<msg::AgentId, double>& ready_times() const { return ready_s_; }  // by agent, seconds since its start
  std::optional<double> all_ready_at() const { return all_ready_at_; }            // seconds since the observer started
  void expect_agents(std::size_t n) { expected_agents_ = n; }
  const std::vector<std::string>& violations() const { return violations_; }
  const std::vector<msg::Event>& events() const { return events_; }
  const std::map<msg::GroupId, GroupRecord>& groups() const { return groups_; }
  const std::vector<msg::SwitchRequest>& switches() const { return switches_; }
  std::uint64_t readings_seen() const { return readings_seen_; }
  double best_reading() const { return best_reading_; }

 private:
  void on_pose(const msg::Pose& p);
  void on_reading(const msg::Reading& r);
  void on_group_state(const msg::GroupState& g);

  dds::Participant participant_;
  dds::Reader<msg::Pose> poses_reader_;
  dds::Reader<msg::Clock> clock_reader_;
  dds::Reader<msg::Event> events_reader_;
  dds::Reader<msg::Reading> readings_reader_;
  dds::Reader<msg::GroupState> groups_reader_;
  dds::Reader<msg::SwitchRequest> switch_reader_;
  dds::WaitSet waitset_;
  std::unique_ptr<dds::Ros2Mirror> mirror_;

  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  msg::Step clock_step_ = 0;
  bool stopped_ = false;
  std::string stop_reason_;
  std::map<msg::AgentId, msg::Pose> poses_;
  std::map<msg::AgentId, double> ready_s_;
  std::optional<double> all_ready_at_;
  std::size_t expected_agents_ = 0;
  std::vector<std::string> violations_;
  std::vector<msg::Event> events_;
  std::map<msg::GroupId, GroupRecord> groups_;
  std::map<msg::AgentId, msg::GroupId> member_of_;
  std::vector<msg::SwitchRequest> switches_;
  std::uint64_t readings_seen_ = 0;
  double best_reading_ = 0.0;
  bool any_reading_ = false;
};

}  // namespace swarm::launcher
