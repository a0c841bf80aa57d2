#pragma once
// ROS 2 standard mirrors of a run (swarm run --ros2; docs/INTEROP.md, "ROS 2"): what ROS 2 tools
// (ros2 topic echo, RViz, Foxglove, rosbag2) show with no swarm package installed.
//
//   rt/swarm/agent_<id>/pose       geometry_msgs/msg/PoseStamped        each agent's pose
//   rt/swarm/agent_<id>/reading    sensor_msgs/msg/Temperature          each reading: value, variance
//   rt/swarm/group_<id>/estimate   geometry_msgs/msg/PoseWithCovarianceStamped   each group estimate
//
// Headers: frame_id "swarm", stamp the run's time (a pose's time_s; step * dt for readings and
// estimates, which carry no time of their own). Types from idl/ros2_std.idl, keyless as ROS 2's;
// writers reliable, transient-local, keep last kMirrorDepth, XCDR1.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "swarm/dds/entity.hpp"

namespace swarm::dds {

inline constexpr int kMirrorDepth = 100;
inline constexpr const char* kMirrorFrame = "swarm";

// The standard messages' DDS type names (as discovery announces them).
inline constexpr const char* kPoseStampedType = "geometry_msgs::msg::dds_::PoseStamped_";
inline constexpr const char* kTemperatureType = "sensor_msgs::msg::dds_::Temperature_";
inline constexpr const char* kPoseWithCovarianceStampedType = "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_";

// The swarm topic names of the mirrors (DDS names: dds_topic_name(..., Naming::ros2)).
std::string mirror_pose_topic(msg::AgentId id);      // "swarm/agent_3/pose"
std::string mirror_reading_topic(msg::AgentId id);   // "swarm/agent_3/reading"
std::string mirror_estimate_topic(msg::GroupId id);  // "swarm/group_4294967297/estimate"

// A ROS 2 stamp (builtin_interfaces/Time) of `seconds` (>= 0), and back.
struct Ros2Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
Ros2Time ros2_time(double seconds);
double ros2_seconds(const Ros2Time& t);

// The quaternion (x, y, z, w) of a rotation by `yaw` about z.
std::array<double, 4> yaw_quaternion(double yaw);

// The 6x6 covariance (row-major over x, y, z, rotation about x, y, z) of a group estimate's
// pose: the centre is the formation's (exact, 0); the orientation points along the estimated
// gradient, and its yaw variance is the gradient's covariance (the state [z, grad z] of eq. (7))
// through theta = atan2(g_y, g_x). Zero when the state is not [z, grad z] or the gradient is 0.
std::array<double, 36> estimate_covariance(const msg::GroupEstimate& e);

class Ros2Mirror {
 public:
  struct Counts {
    std::uint64_t poses = 0, readings = 0, estimates = 0;
  };
  // `p`: a participant of Naming::ros2 (the launcher's). Readers of swarm/pose, swarm/reading (every
  // agent's partition) and swarm/group/estimate keep all, so that nothing is mirrored late or
  // lost to a keep-last depth; the agents' mirror writers are made here, before the run's first
  // pose, so that a ROS 2 node started first gets every sample. `reading_variance`: Var(w) of
  // a reading (the world's noise model).
  Ros2Mirror(Participant& p, std::uint32_t agents, double dt,
             std::function<double(const msg::Reading&)> reading_variance);
  ~Ros2Mirror();
  Ros2Mirror(const Ros2Mirror&) = delete;
  Ros2Mirror& operator=(const Ros2Mirror&) = delete;
  // Takes what arrived and writes its mirrors; never blocks.
  void poll();
  const Counts& written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::dds
