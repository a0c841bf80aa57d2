// ROS 2 standard mirrors (ros2_mirror.hpp): swarm's poses, readings and group estimates
// rewritten as geometry_msgs and sensor_msgs samples (types from idl/ros2_std.idl).
#include "swarm/dds/ros2_mirror.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <utility>

#include "ros2_std.h"
#include "swarm/dds/topics.hpp"

namespace swarm::dds {

std::string mirror_pose_topic(msg::AgentId id) { return "swarm/agent_" + std::to_string(id) + "/pose"; }
std::string mirror_reading_topic(msg::AgentId id) { return "swarm/agent_" + std::to_string(id) + "/reading"; }
std::string mirror_estimate_topic(msg::GroupId id) { return "swarm/group_" + std::to_string(id) + "/estimate"; }

Ros2Time ros2_time(double seconds) {
  if (!(seconds >= 0.0)) seconds = 0.0;
  double whole = std::floor(seconds);
  auto nanosec = static_cast<std::int64_t>(std::llround((seconds - whole) * 1e9));
  if (nanosec >= 1000000000) {
    nanosec -= 1000000000;
    whole += 1.0;
  }
  return Ros2Time{static_cast<std::int32_t>(whole), static_cast<std::uint32_t>(nanosec)};
}

double ros2_seconds(const Ros2Time& t) { return static_cast<double>(t.sec) + static_cast<double>(t.nanosec) * 1e-9; }

std::array<double, 4> yaw_quaternion(double yaw) { return {0.0, 0.0, std::sin(yaw / 2.0), std::cos(yaw / 2.0)}; }

std::array<double, 36> estimate_covariance(const msg::GroupEstimate& e) {
  std::array<double, 36> c{};
  const std::size_t dim = e.state.size();
  // [z, g_x, g_y] (2D) or [z, g_x, g_y, g_z] (3D), with P_k row-major dim x dim.
  if ((dim != 3 && dim != 4) || e.covariance.size() != dim * dim) return c;
  const double gx = e.gradient.x(), gy = e.gradient.y(), g2 = gx * gx + gy * gy;
  if (!(g2 > 0.0)) return c;
  const double jx = -gy / g2, jy = gx / g2;  // d theta / d (g_x, g_y)
  const auto P = [&](std::size_t i, std::size_t j) { return e.covariance[i * dim + j]; };
  c[35] = jx * jx * P(1, 1) + 2.0 * jx * jy * P(1, 2) + jy * jy * P(2, 2);
  return c;
}

namespace {

// swarm's topics read with their own QoS but KEEP_ALL, as the recorder reads them.
template <typename M>
struct TapTopic {
  static constexpr const char* name = Topic<M>::name;
  static const dds_qos_t* qos() {
    static const dds_qos_t* q = [] {
      dds_qos_t* x = dds_create_qos();
      dds_copy_qos(x, Topic<M>::qos());
      dds_qset_history(x, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
      return x;
    }();
    return q;
  }
};

const dds_qos_t* mirror_qos() {
  static const dds_qos_t* q = [] {
    dds_qos_t* x = dds_create_qos();
    dds_qset_reliability(x, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(x, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(x, DDS_HISTORY_KEEP_LAST, kMirrorDepth);
    dds_qset_durability_service(x, 0, DDS_HISTORY_KEEP_LAST, kMirrorDepth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED);
    return x;
  }();
  return q;
}

std_msgs_msg_dds__Header_ header(double seconds) {
  const Ros2Time t = ros2_time(seconds);
  std_msgs_msg_dds__Header_ h{};
  h.stamp.sec = t.sec;
  h.stamp.nanosec = t.nanosec;
  h.frame_id = const_cast<char*>(kMirrorFrame);
  return h;
}

geometry_msgs_msg_dds__Pose_ pose_of(const Vec3& at, double yaw) {
  const auto q = yaw_quaternion(yaw);
  geometry_msgs_msg_dds__Pose_ p{};
  p.position = {at.x(), at.y(), at.z()};
  p.orientation = {q[0], q[1], q[2], q[3]};
  return p;
}

}  // namespace

struct Ros2Mirror::Impl {
  Participant& p;
  double dt;
  std::function<double(const msg::Reading&)> variance;
  Reader<msg::Pose, TapTopic<msg::Pose>> poses;
  Reader<msg::Reading, TapTopic<msg::Reading>> readings;
  Reader<msg::GroupEstimate, TapTopic<msg::GroupEstimate>> estimates;
  std::map<msg::AgentId, Entity> pose_w, reading_w;  // owned entities: the writers
  std::map<msg::AgentId, dds_entity_t> pose_h, reading_h;
  std::map<msg::GroupId, std::pair<Entity, dds_entity_t>> estimate_w;
  Counts counts;

  Impl(Participant& part, std::uint32_t agents, double step_dt, std::function<double(const msg::Reading&)> var)
      : p(part),
        dt(step_dt),
        variance(std::move(var)),
        poses(part),
        readings(part, kAllAgentsPartition),
        estimates(part) {
    if (p.naming() != Naming::ros2) throw std::invalid_argument("ROS 2 mirrors need a participant of ROS 2 naming");
    for (msg::AgentId id = 0; id < agents; ++id) {
      pose_h[id] = make(pose_w[id], &geometry_msgs_msg_dds__PoseStamped__desc, mirror_pose_topic(id));
      reading_h[id] = make(reading_w[id], &sensor_msgs_msg_dds__Temperature__desc, mirror_reading_topic(id));
    }
  }

  dds_entity_t make(Entity& owner, const dds_topic_descriptor_t* desc, const std::string& name) {
    auto [owned, w] = detail::make_writer(p, p.topic(desc, name.c_str()), mirror_qos(), "");
    owner = Entity(owned);
    return w;
  }

  dds_entity_t writer_of(std::map<msg::AgentId, Entity>& owners, std::map<msg::AgentId, dds_entity_t>& handles,
                         msg::AgentId id, const dds_topic_descriptor_t* desc, const std::string& name) {
    if (const auto it = handles.find(id); it != handles.end()) return it->second;
    return handles[id] = make(owners[id], desc, name);  // an agent beyond the run's count (ingress allows none)
  }

  void poll() {
    for (const auto& s : poses.take()) {
      if (!s.valid) continue;
      const msg::Pose& m = s.data;
      geometry_msgs_msg_dds__PoseStamped_ w{};
      w.header = header(m.time_s);
      w.pose = pose_of(m.position, m.heading);
      const dds_entity_t wr = writer_of(pose_w, pose_h, m.agent_id, &geometry_msgs_msg_dds__PoseStamped__desc,
                                        mirror_pose_topic(m.agent_id));
      check(dds_write(wr, &w), "write mirror pose");
      ++counts.poses;
    }
    for (const auto& s : readings.take()) {
      if (!s.valid || s.data.dropped) continue;  // a lost reading's value means nothing
      const msg::Reading& m = s.data;
      sensor_msgs_msg_dds__Temperature_ w{};
      w.header = header(static_cast<double>(m.step) * dt);
      w.temperature = m.value;
      w.variance = variance ? variance(m) : 0.0;
      const dds_entity_t wr = writer_of(reading_w, reading_h, m.agent_id, &sensor_msgs_msg_dds__Temperature__desc,
                                        mirror_reading_topic(m.agent_id));
      check(dds_write(wr, &w), "write mirror reading");
      ++counts.readings;
    }
    for (const auto& s : estimates.take()) {
      if (!s.valid) continue;
      const msg::GroupEstimate& m = s.data;
      auto it = estimate_w.find(m.group_id);
      if (it == estimate_w.end()) {
        Entity owner;
        const dds_entity_t w =
            make(owner, &geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc, mirror_estimate_topic(m.group_id));
        it = estimate_w.emplace(m.group_id, std::make_pair(std::move(owner), w)).first;
      }
      geometry_msgs_msg_dds__PoseWithCovarianceStamped_ w{};
      w.header = header(static_cast<double>(m.step) * dt);
      w.pose.pose = pose_of(m.center, std::atan2(m.gradient.y(), m.gradient.x()));
      const auto c = estimate_covariance(m);
      std::memcpy(w.pose.covariance, c.data(), sizeof w.pose.covariance);
      check(dds_write(it->second.second, &w), "write mirror estimate");
      ++counts.estimates;
    }
  }
};

static_assert(sizeof(geometry_msgs_msg_dds__double__36) == 36 * sizeof(double));

Ros2Mirror::Ros2Mirror(Participant& p, std::uint32_t agents, double dt,
                       std::function<double(const msg::Reading&)> reading_variance)
    : impl_(std::make_unique<Impl>(p, agents, dt, std::move(reading_variance))) {}
Ros2Mirror::~Ros2Mirror() = default;
void Ros2Mirror::poll() { impl_->poll(); }
const Ros2Mirror::Counts& Ros2Mirror::written() const { return impl_->counts; }

}  // namespace swarm::dds
