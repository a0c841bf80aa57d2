// Conversions between swarm_messages and the C types generated from idl/swarm.idl, the QoS of
// every topic, and the typed write/take used by Writer<M> and Reader<M>.
#include "swarm/dds/topics.hpp"

#include <cstring>

#include "swarm.h"
#include "swarm_ros2.h"
// Each swarm_msgs_msg_dds__X_ (ROS 2 naming) is binary-identical to swarm_msg_X, so samples are
// converted to and from swarm_msg_X alone and written or taken through either descriptor.
#include "swarm_ros2_layout.hpp"

namespace swarm::dds {
namespace {

// ---- QoS -------------------------------------------------------------------------------------
enum class Durability { Volatile, TransientLocal };

dds_qos_t* make_qos(Durability d, int depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, d == Durability::TransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  const dds_history_kind_t kind = depth <= 0 ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST;
  const int32_t keep = depth <= 0 ? DDS_LENGTH_UNLIMITED : depth;
  dds_qset_history(q, kind, keep);
  // What a transient-local writer keeps for a reader that matches late (the recorder, a restarted
  // process) is set by the durability-service history, not the history above; Cyclone's default
  // is the last sample per instance only, so a late match would lose every earlier one (the
  // recording would then lack the run's first poses, readings and events).
  if (d == Durability::TransientLocal)
    dds_qset_durability_service(q, 0, kind, keep, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  // A process that dies leaves its instances NOT_ALIVE_DISPOSED (autodispose), which the
  // readers use to tell a departed agent from a silent one.
  dds_qset_writer_data_lifecycle(q, true);
  return q;
}

// ---- scalar helpers --------------------------------------------------------------------------
inline swarm_msg_Vec3 to_wire(const Vec3& v) { return swarm_msg_Vec3{v.x(), v.y(), v.z()}; }
inline Vec3 from_wire(const swarm_msg_Vec3& v) { return Vec3(v.x, v.y, v.z); }
inline char* cstr(const std::string& s) { return const_cast<char*>(s.c_str()); }
inline std::string str(const char* p) { return p ? std::string(p) : std::string(); }

template <typename Seq, typename T>
Seq seq_of(const std::vector<T>& v) {
  Seq s{};
  s._maximum = s._length = static_cast<std::uint32_t>(v.size());
  s._buffer = const_cast<T*>(v.data());
  s._release = false;
  return s;
}
template <typename T, typename Seq>
std::vector<T> vec_of(const Seq& s) {
  if (!s._buffer || s._length == 0) return {};
  return std::vector<T>(s._buffer, s._buffer + s._length);
}

// Storage for nested sequences while a sample is being written (dds_write copies synchronously).
struct Scratch {
  std::vector<swarm_msg_FormationTarget> targets;
  std::vector<swarm_msg_TopicCount> counts;
};

// ---- per type --------------------------------------------------------------------------------
void conv(const msg::Pose& m, swarm_msg_Pose& w, Scratch&) {
  w.agent_id = m.agent_id;
  w.incarnation = m.incarnation;
  w.step = m.step;
  w.time_s = m.time_s;
  w.position = to_wire(m.position);
  w.velocity = to_wire(m.velocity);
  w.heading = m.heading;
  w.mode = static_cast<swarm_msg_Mode>(m.mode);
  w.group_id = m.group_id;
}
void conv(const swarm_msg_Pose& w, msg::Pose& m) {
  m.agent_id = w.agent_id;
  m.incarnation = w.incarnation;
  m.step = w.step;
  m.time_s = w.time_s;
  m.position = from_wire(w.position);
  m.velocity = from_wire(w.velocity);
  m.heading = w.heading;
  m.mode = static_cast<msg::Mode>(w.mode);
  m.group_id = w.group_id;
}

void conv(const msg::Reading& m, swarm_msg_Reading& w, Scratch&) {
  w.agent_id = m.agent_id;
  w.incarnation = m.incarnation;
  w.step = m.step;
  w.deliver_step = m.deliver_step;
  w.position = to_wire(m.position);
  w.value = m.value;
  w.bearings = seq_of<dds_sequence_double>(m.bearings);
  w.taken_time_s = m.taken_time_s;
  w.delivered_time_s = m.delivered_time_s;
  w.latency_ms = m.latency_ms;
  w.dropped = m.dropped;
}
void conv(const swarm_msg_Reading& w, msg::Reading& m) {
  m.agent_id = w.agent_id;
  m.incarnation = w.incarnation;
  m.step = w.step;
  m.deliver_step = w.deliver_step;
  m.position = from_wire(w.position);
  m.value = w.value;
  m.bearings = vec_of<double>(w.bearings);
  m.taken_time_s = w.taken_time_s;
  m.delivered_time_s = w.delivered_time_s;
  m.latency_ms = w.latency_ms;
  m.dropped = w.dropped;
}

void conv(const msg::Measurement& m, swarm_msg_Measurement& w, Scratch&) {
  w.agent_id = m.agent_id;
  w.step = m.step;
  w.position = to_wire(m.position);
  w.value = m.value;
  w.noise_variance = m.noise_variance;
  w.group_id = m.group_id;
  w.bearings = seq_of<dds_sequence_double>(m.bearings);
  w.missing = m.missing;
}
void conv(const swarm_msg_Measurement& w, msg::Measurement& m) {
  m.agent_id = w.agent_id;
  m.step = w.step;
  m.position = from_wire(w.position);
  m.value = w.value;
  m.noise_variance = w.noise_variance;
  m.group_id = w.group_id;
  m.bearings = vec_of<double>(w.bearings);
  m.missing = w.missing;
}

void conv(const msg::Clock& m, swarm_msg_Clock& w, Scratch&) {
  w.world_id = m.world_id;
  w.step = m.step;
  w.time_s = m.time_s;
  w.dt = m.dt;
  w.live_agents = m.live_agents;
  w.lockstep = m.lockstep;
  w.stop = m.stop;
  w.reason = cstr(m.reason);
}
void conv(const swarm_msg_Clock& w, msg::Clock& m) {
  m.world_id = w.world_id;
  m.step = w.step;
  m.time_s = w.time_s;
  m.dt = w.dt;
  m.live_agents = w.live_agents;
  m.lockstep = w.lockstep;
  m.stop = w.stop;
  m.reason = str(w.reason);
}

void conv(const msg::GroupMessage& m, swarm_msg_GroupMessage& w, Scratch&) {
  w.sender = m.sender;
  w.seq = m.seq;
  w.kind = static_cast<swarm_msg_GroupMsgKind>(m.kind);
  w.request_id = m.request_id;
  w.group_id = m.group_id;
  w.epoch = m.epoch;
  w.recipients = seq_of<dds_sequence_uint32>(m.recipients);
  w.members = seq_of<dds_sequence_uint32>(m.members);
  w.n_min = m.n_min;
  w.step = m.step;
  w.time_s = m.time_s;
  w.reason = cstr(m.reason);
}
void conv(const swarm_msg_GroupMessage& w, msg::GroupMessage& m) {
  m.sender = w.sender;
  m.seq = w.seq;
  m.kind = static_cast<msg::GroupMsgKind>(w.kind);
  m.request_id = w.request_id;
  m.group_id = w.group_id;
  m.epoch = w.epoch;
  m.recipients = vec_of<std::uint32_t>(w.recipients);
  m.members = vec_of<std::uint32_t>(w.members);
  m.n_min = w.n_min;
  m.step = w.step;
  m.time_s = w.time_s;
  m.reason = str(w.reason);
}

void conv(const msg::GroupState& m, swarm_msg_GroupState& w, Scratch&) {
  w.group_id = m.group_id;
  w.epoch = m.epoch;
  w.members = seq_of<dds_sequence_uint32>(m.members);
  w.estimator_id = m.estimator_id;
  w.n_min = m.n_min;
  w.formed_step = m.formed_step;
  w.step = m.step;
  w.dissolved = m.dissolved;
  w.change = cstr(m.change);
  w.reason = cstr(m.reason);
}
void conv(const swarm_msg_GroupState& w, msg::GroupState& m) {
  m.group_id = w.group_id;
  m.epoch = w.epoch;
  m.members = vec_of<std::uint32_t>(w.members);
  m.estimator_id = w.estimator_id;
  m.n_min = w.n_min;
  m.formed_step = w.formed_step;
  m.step = w.step;
  m.dissolved = w.dissolved;
  m.change = str(w.change);
  m.reason = str(w.reason);
}

void conv(const msg::GroupEstimate& m, swarm_msg_GroupEstimate& w, Scratch& s) {
  w.group_id = m.group_id;
  w.step = m.step;
  w.estimator_id = m.estimator_id;
  w.epoch = m.epoch;
  w.center = to_wire(m.center);
  w.value = m.value;
  w.gradient = to_wire(m.gradient);
  w.state = seq_of<dds_sequence_double>(m.state);
  w.covariance = seq_of<dds_sequence_double>(m.covariance);
  w.hessian = seq_of<dds_sequence_double>(m.hessian);
  s.targets.clear();
  for (const auto& t : m.targets) s.targets.push_back(swarm_msg_FormationTarget{t.agent_id, to_wire(t.position)});
  w.targets = seq_of<dds_sequence_swarm_msg_FormationTarget>(s.targets);
  w.snr = m.snr;
  w.filter = cstr(m.filter);
  w.dissolve = m.dissolve;
}
void conv(const swarm_msg_GroupEstimate& w, msg::GroupEstimate& m) {
  m.group_id = w.group_id;
  m.step = w.step;
  m.estimator_id = w.estimator_id;
  m.epoch = w.epoch;
  m.center = from_wire(w.center);
  m.value = w.value;
  m.gradient = from_wire(w.gradient);
  m.state = vec_of<double>(w.state);
  m.covariance = vec_of<double>(w.covariance);
  m.hessian = vec_of<double>(w.hessian);
  m.targets.clear();
  if (w.targets._buffer)
    for (std::uint32_t i = 0; i < w.targets._length; ++i)
      m.targets.push_back(
          msg::FormationTarget{w.targets._buffer[i].agent_id, from_wire(w.targets._buffer[i].position)});
  m.snr = w.snr;
  m.filter = str(w.filter);
  m.dissolve = w.dissolve;
}

void conv(const msg::SwitchRequest& m, swarm_msg_SwitchRequest& w, Scratch&) {
  w.agent_id = m.agent_id;
  w.step = m.step;
  w.from = static_cast<swarm_msg_Mode>(m.from);
  w.to = static_cast<swarm_msg_Mode>(m.to);
  w.n_min = m.n_min;
  w.position = to_wire(m.position);
  w.reason = cstr(m.reason);
}
void conv(const swarm_msg_SwitchRequest& w, msg::SwitchRequest& m) {
  m.agent_id = w.agent_id;
  m.step = w.step;
  m.from = static_cast<msg::Mode>(w.from);
  m.to = static_cast<msg::Mode>(w.to);
  m.n_min = w.n_min;
  m.position = from_wire(w.position);
  m.reason = str(w.reason);
}

void conv(const msg::Event& m, swarm_msg_Event& w, Scratch&) {
  w.source_id = m.source_id;
  w.seq = m.seq;
  w.step = m.step;
  w.time_s = m.time_s;
  w.component = cstr(m.component);
  w.kind = cstr(m.kind);
  w.severity = m.severity;
  w.detail = cstr(m.detail);
}
void conv(const swarm_msg_Event& w, msg::Event& m) {
  m.source_id = w.source_id;
  m.seq = w.seq;
  m.step = w.step;
  m.time_s = w.time_s;
  m.component = str(w.component);
  m.kind = str(w.kind);
  m.severity = w.severity;
  m.detail = str(w.detail);
}

void conv(const msg::TargetState& m, swarm_msg_TargetState& w, Scratch&) {
  w.target_id = m.target_id;
  w.step = m.step;
  w.position = to_wire(m.position);
  w.velocity = to_wire(m.velocity);
}
void conv(const swarm_msg_TargetState& w, msg::TargetState& m) {
  m.target_id = w.target_id;
  m.step = w.step;
  m.position = from_wire(w.position);
  m.velocity = from_wire(w.velocity);
}

void conv(const msg::PublisherReport& m, swarm_msg_PublisherReport& w, Scratch& s) {
  w.process = cstr(m.process);
  w.pid = m.pid;
  s.counts.clear();
  for (const auto& c : m.counts)
    s.counts.push_back(swarm_msg_TopicCount{cstr(c.topic), c.written, c.received, c.dropped});
  w.counts = seq_of<dds_sequence_swarm_msg_TopicCount>(s.counts);
}
void conv(const swarm_msg_PublisherReport& w, msg::PublisherReport& m) {
  m.process = str(w.process);
  m.pid = w.pid;
  m.counts.clear();
  if (w.counts._buffer)
    for (std::uint32_t i = 0; i < w.counts._length; ++i) {
      const auto& c = w.counts._buffer[i];
      m.counts.push_back(msg::TopicCount{str(c.topic), c.written, c.received, c.dropped});
    }
}

// ---- generic write/take ----------------------------------------------------------------------
template <typename M, typename W>
dds_return_t write_impl(dds_entity_t writer, const M& m, bool dispose) {
  W w;
  std::memset(&w, 0, sizeof w);
  Scratch s;
  conv(m, w, s);
  return dispose ? dds_dispose(writer, &w) : dds_write(writer, &w);
}

template <typename M, typename W>
dds_return_t take_impl(dds_entity_t reader, std::vector<Sample<M>>& out, std::size_t max) {
  constexpr std::size_t kBatch = 64;
  void* buf[kBatch];
  dds_sample_info_t info[kBatch];
  while (out.size() < max) {
    buf[0] = nullptr;
    const std::size_t want = std::min(kBatch, max - out.size());
    const dds_return_t n = dds_take(reader, buf, info, want, static_cast<std::uint32_t>(want));
    if (n < 0) return n;
    for (dds_return_t i = 0; i < n; ++i) {
      Sample<M> smp;
      smp.valid = info[i].valid_data;
      smp.alive = info[i].instance_state == DDS_IST_ALIVE;
      smp.publication = info[i].publication_handle;
      smp.instance = info[i].instance_handle;
      smp.source_timestamp_ns = info[i].source_timestamp;
      conv(*static_cast<const W*>(buf[i]), smp.data);  // invalid samples still carry the key
      out.push_back(std::move(smp));
    }
    if (n > 0) dds_return_loan(reader, buf, n);
    if (static_cast<std::size_t>(n) < want) break;
  }
  return 0;
}

}  // namespace

#define SWARM_DDS_WIRE(Type, Durab, Depth)                                                                   \
  const dds_qos_t* Topic<msg::Type>::qos() {                                                                 \
    static const dds_qos_t* q = make_qos(Durability::Durab, Depth);                                          \
    return q;                                                                                                \
  }                                                                                                          \
  template <>                                                                                                \
  const dds_topic_descriptor_t* Wire<msg::Type>::descriptor(Naming n) {                                      \
    return n == Naming::ros2 ? &swarm_msgs_msg_dds__##Type##__desc : &swarm_msg_##Type##_desc;               \
  }                                                                                                          \
  template <>                                                                                                \
  dds_return_t Wire<msg::Type>::write(dds_entity_t w, const msg::Type& m) {                                  \
    return write_impl<msg::Type, swarm_msg_##Type>(w, m, false);                                             \
  }                                                                                                          \
  template <>                                                                                                \
  dds_return_t Wire<msg::Type>::dispose(dds_entity_t w, const msg::Type& m) {                                \
    return write_impl<msg::Type, swarm_msg_##Type>(w, m, true);                                              \
  }                                                                                                          \
  template <>                                                                                                \
  dds_return_t Wire<msg::Type>::take(dds_entity_t r, std::vector<Sample<msg::Type>>& out, std::size_t max) { \
    return take_impl<msg::Type, swarm_msg_##Type>(r, out, max);                                              \
  }

// QoS table (docs/ARCHITECTURE.md explains each line). Depth 0 = KEEP_ALL.
SWARM_DDS_WIRE(Pose, TransientLocal, 8)           // latest poses per agent; late joiners get them
SWARM_DDS_WIRE(Reading, TransientLocal, 16)       // per agent; survives a late reader match
SWARM_DDS_WIRE(Measurement, Volatile, 32)         // per agent; group members need every one
SWARM_DDS_WIRE(Clock, TransientLocal, 8)          // the current step (and a few before it)
SWARM_DDS_WIRE(GroupMessage, Volatile, 0)         // protocol traffic: keep all, protocol dedups
SWARM_DDS_WIRE(GroupState, TransientLocal, 1)     // committed membership per group
SWARM_DDS_WIRE(GroupEstimate, TransientLocal, 8)  // filter states per group (takeover: the newest)
SWARM_DDS_WIRE(SwitchRequest, TransientLocal, 4)  // per agent
SWARM_DDS_WIRE(Event, TransientLocal, 0)          // the run's log: keep all, late recorder gets them
SWARM_DDS_WIRE(TargetState, TransientLocal, 8)    // for the recorder, which may match late
SWARM_DDS_WIRE(PublisherReport, TransientLocal, 1)

#undef SWARM_DDS_WIRE

// The latest presence per agent (a late joiner gets every agent's current one).
const dds_qos_t* PresenceTopic::qos() {
  static const dds_qos_t* q = make_qos(Durability::TransientLocal, 1);
  return q;
}

}  // namespace swarm::dds
