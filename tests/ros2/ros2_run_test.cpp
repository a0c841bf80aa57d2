// A `swarm run --ros2` read as a ROS 2 node would read it, with no ROS 2 here: a plain Cyclone DDS
// participant with ROS 2's topic names ("rt/swarm/pose"), ROS 2's type names
// ("swarm_msgs::msg::dds_::Pose_", generated from idl/swarm.idl in ROS 2's layout) and the
// standard messages' IDL (idl/ros2_std.idl: geometry_msgs/PoseStamped, sensor_msgs/Temperature,
// geometry_msgs/PoseWithCovarianceStamped) reads the run; every value it gets equals what the
// recorder stored in run.db, and discovery announces ROS 2's type names. A run without --ros2
// keeps swarm's names.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include "../integration/swarm_process.hpp"
#include "ros2_std.h"
#include "swarm/dds/ros2_mirror.hpp"
#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm_ros2.h"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

constexpr int kAgents = 3;
constexpr double kDt = 0.1;

// What discovery announced of one publication.
struct Announced {
  std::string type;
  std::string identity;                       // its USER_DATA (a swarm process's name)
  std::vector<std::int32_t> representations;  // data representation QoS (empty: not set)
};

// Keys and values of what the plain reader received.
struct PoseRx {
  std::uint32_t agent, incarnation;
  std::uint64_t step;
  double t, x, y, z, heading;
  std::uint64_t group;
};
struct ReadingRx {
  std::uint32_t agent;
  std::uint64_t step;
  double value, x, y;
  bool dropped;
};
struct EstimateRx {
  std::uint64_t group, step;
  double cx, cy, value, gx, gy;
};
struct StampedPoseRx {
  std::uint32_t agent;
  double t, x, y, z, qx, qy, qz, qw;
  std::string frame;
};
struct TemperatureRx {
  std::uint32_t agent;
  double t, value, variance;
  std::string frame;
};
struct EstimatePoseRx {
  std::uint64_t group;
  double t, x, y, qz, qw, yaw_var;
  std::string frame;
};

dds_qos_t* reader_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return q;
}

// Takes every sample of `reader` as T, calls f(sample) for each valid one.
template <typename T, typename F>
void take_all(dds_entity_t reader, F&& f) {
  void* buf[64];
  dds_sample_info_t info[64];
  for (;;) {
    buf[0] = nullptr;
    const dds_return_t n = dds_take(reader, buf, info, 64, 64);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i)
      if (info[i].valid_data) f(*static_cast<const T*>(buf[i]));
    dds_return_loan(reader, buf, n);
  }
}

// The plain DDS program: one participant of its own (no USER_DATA: an outside observer).
class PlainRos2Reader {
 public:
  explicit PlainRos2Reader(dds_domainid_t domain) : pp_(dds_create_participant(domain, nullptr, nullptr)) {
    if (pp_ < 0) throw std::runtime_error("create participant");
    pubs_ = dds_create_reader(pp_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    dds_qos_t* sq = dds_create_qos();
    dds_qset_partition1(sq, "agent.*");
    readings_sub_ = dds_create_subscriber(pp_, sq, nullptr);
    dds_delete_qos(sq);
    pose_ = reader(pp_, &swarm_msgs_msg_dds__Pose__desc, "rt/swarm/pose");
    reading_ = reader(readings_sub_, &swarm_msgs_msg_dds__Reading__desc, "rt/swarm/reading");
    estimate_ = reader(pp_, &swarm_msgs_msg_dds__GroupEstimate__desc, "rt/swarm/group/estimate");
    for (int id = 0; id < kAgents; ++id) {
      mirror_pose_[id] =
          reader(pp_, &geometry_msgs_msg_dds__PoseStamped__desc, "rt/swarm/agent_" + std::to_string(id) + "/pose");
      mirror_reading_[id] =
          reader(pp_, &sensor_msgs_msg_dds__Temperature__desc, "rt/swarm/agent_" + std::to_string(id) + "/reading");
    }
  }
  ~PlainRos2Reader() { dds_delete(pp_); }
  PlainRos2Reader(const PlainRos2Reader&) = delete;
  PlainRos2Reader& operator=(const PlainRos2Reader&) = delete;

  void poll() {
    discover();
    take_all<swarm_msgs_msg_dds__Pose_>(pose_, [&](const swarm_msgs_msg_dds__Pose_& s) {
      poses.push_back({s.agent_id, s.incarnation, s.step, s.time_s, s.position.x, s.position.y, s.position.z, s.heading,
                       s.group_id});
    });
    take_all<swarm_msgs_msg_dds__Reading_>(reading_, [&](const swarm_msgs_msg_dds__Reading_& s) {
      readings.push_back({s.agent_id, s.step, s.value, s.position.x, s.position.y, s.dropped});
    });
    take_all<swarm_msgs_msg_dds__GroupEstimate_>(estimate_, [&](const swarm_msgs_msg_dds__GroupEstimate_& s) {
      estimates.push_back({s.group_id, s.step, s.center.x, s.center.y, s.value, s.gradient.x, s.gradient.y});
    });
    const auto secs = [](const std_msgs_msg_dds__Header_& h) { return h.stamp.sec + h.stamp.nanosec * 1e-9; };
    const auto frame = [](const std_msgs_msg_dds__Header_& h) { return std::string(h.frame_id ? h.frame_id : ""); };
    for (const auto& [id, r] : mirror_pose_)
      take_all<geometry_msgs_msg_dds__PoseStamped_>(r, [&, id = id](const geometry_msgs_msg_dds__PoseStamped_& s) {
        const auto& p = s.pose;
        stamped.push_back({static_cast<std::uint32_t>(id), secs(s.header), p.position.x, p.position.y, p.position.z,
                           p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w, frame(s.header)});
      });
    for (const auto& [id, r] : mirror_reading_)
      take_all<sensor_msgs_msg_dds__Temperature_>(r, [&, id = id](const sensor_msgs_msg_dds__Temperature_& s) {
        temperatures.push_back(
            {static_cast<std::uint32_t>(id), secs(s.header), s.temperature, s.variance, frame(s.header)});
      });
    for (const auto& [gid, r] : mirror_estimate_)
      take_all<geometry_msgs_msg_dds__PoseWithCovarianceStamped_>(
          r, [&, gid = gid](const geometry_msgs_msg_dds__PoseWithCovarianceStamped_& s) {
            const auto& p = s.pose.pose;
            estimate_poses.push_back({gid, secs(s.header), p.position.x, p.position.y, p.orientation.z, p.orientation.w,
                                      s.pose.covariance[35], frame(s.header)});
          });
  }

  // Topic name -> what discovery announced of its publications (the last one seen).
  std::map<std::string, Announced> publications;
  std::vector<PoseRx> poses;
  std::vector<ReadingRx> readings;
  std::vector<EstimateRx> estimates;
  std::vector<StampedPoseRx> stamped;
  std::vector<TemperatureRx> temperatures;
  std::vector<EstimatePoseRx> estimate_poses;

 private:
  dds_entity_t reader(dds_entity_t parent, const dds_topic_descriptor_t* desc, const std::string& name) {
    const dds_entity_t t = dds_create_topic(pp_, desc, name.c_str(), nullptr, nullptr);
    if (t < 0) throw std::runtime_error("create topic " + name);
    dds_qos_t* q = reader_qos();
    const dds_entity_t r = dds_create_reader(parent, t, q, nullptr);
    dds_delete_qos(q);
    if (r < 0) throw std::runtime_error("create reader " + name);
    return r;
  }

  // Every publication discovery announces; a group's estimate mirror gets a reader when its
  // topic appears (group ids are the run's).
  void discover() {
    static const std::regex group_estimate("rt/swarm/group_([0-9]+)/estimate");
    take_all<dds_builtintopic_endpoint_t>(pubs_, [&](const dds_builtintopic_endpoint_t& e) {
      if (!e.topic_name || !e.type_name) return;
      Announced a;
      a.type = e.type_name;
      void* data = nullptr;
      size_t size = 0;
      if (e.qos && dds_qget_userdata(e.qos, &data, &size) && data)
        a.identity.assign(static_cast<const char*>(data), size);
      dds_free(data);
      uint32_t n = 0;
      dds_data_representation_id_t* ids = nullptr;
      if (e.qos && dds_qget_data_representation(e.qos, &n, &ids))
        for (uint32_t i = 0; i < n; ++i) a.representations.push_back(ids[i]);
      dds_free(ids);
      const std::string topic = e.topic_name;
      publications[topic] = a;
      std::smatch m;
      if (std::regex_match(topic, m, group_estimate)) {
        const std::uint64_t gid = std::stoull(m[1]);
        if (!mirror_estimate_.count(gid))
          mirror_estimate_[gid] = reader(pp_, &geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc, topic);
      }
    });
  }

  dds_entity_t pp_;
  dds_entity_t pubs_ = 0, readings_sub_ = 0, pose_ = 0, reading_ = 0, estimate_ = 0;
  std::map<int, dds_entity_t> mirror_pose_, mirror_reading_;
  std::map<std::uint64_t, dds_entity_t> mirror_estimate_;
};

// Sec. 6.3.2's run (3 agents that form a cooperative group and dissolve it), cut at 280 steps as
// the interop test's: poses, readings and group estimates all occur. 5 ms per reading keeps the pace one an outside
// reader follows on a loaded 2-core machine.
std::string ros2_scenario(const std::string& dir) {
  std::ifstream f(scenario_path("thesis-6.3.2-mu1.3"));
  std::string yaml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  yaml = std::regex_replace(yaml, std::regex("max_steps: 600"), "max_steps: 280");
  yaml = std::regex_replace(yaml, std::regex("name: thesis-6.3.2-mu1.3"), "name: ros2-6.3.2");
  yaml += "\nlatency: {kind: constant, ms: 5}\n";
  return write_scenario(dir, "ros2-6.3.2", yaml);
}

// Runs `argv` (a swarm run) while `reader` polls, and a last few polls after it ended.
int run_while_reading(PlainRos2Reader& reader, const std::vector<std::string>& argv, const std::string& out) {
  Child run = Child::start(argv, out);
  int status = 0, rc = -1;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (std::chrono::steady_clock::now() < deadline) {
    reader.poll();
    if (::waitpid(run.pid, &status, WNOHANG) == run.pid) {
      rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    std::this_thread::sleep_for(10ms);
  }
  if (rc == -1) {
    ::kill(run.pid, SIGKILL);
    ::waitpid(run.pid, &status, 0);
  }
  reader.poll();  // what arrived as the run ended
  return rc;
}

struct Tally {
  std::size_t compared = 0, mismatches = 0, unmatched = 0;
  std::string first;
  void check(bool equal, const std::string& what) {
    ++compared;
    if (!equal && mismatches++ == 0) first = what;
  }
  void none(const std::string& what) {
    if (unmatched++ == 0 && first.empty()) first = "no row for " + what;
  }
};

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

TEST(Ros2Naming, APlainDdsReaderWithRos2TypeNamesReadsARos2RunAndEveryValueEqualsTheRecordedOne) {
  const std::string dir = fresh_dir("ros2-run");
  std::filesystem::create_directories(dir);
  const std::string run_dir = dir + "/run";
  const runtime::DomainLease lease;
  // The reader starts first, and the world's first step waits until it is matched (--observers
  // 1, which finds it under ROS 2's topic names too).
  PlainRos2Reader reader(static_cast<dds_domainid_t>(lease.domain()));
  const int rc = run_while_reading(reader,
                                   {bin("swarm"), "run", ros2_scenario(dir), "--ros2", "--observers", "1", "--domain",
                                    std::to_string(lease.domain()), "--quiet", "--json", "--out", run_dir},
                                   dir + "/run.out");
  const std::string out = Child{0, dir + "/run.out"}.output();
  ASSERT_TRUE(rc == 0 || rc == 1) << "exit " << rc << ": " << out;  // 280 steps end it before it converges (1)
  const json summary = json::parse(out, nullptr, false);
  ASSERT_TRUE(summary.is_object()) << out;
  ASSERT_EQ(summary.value("reason", ""), "max_steps") << out;
  EXPECT_EQ(summary["dds_naming"]["naming"], "ros2") << summary["dds_naming"].dump();
  EXPECT_EQ(summary.value("violations", json::array()).size(), 0u) << summary.dump();

  // Discovery: ROS 2's names, XCDR1, for swarm's types and the standard mirrors.
  const std::map<std::string, std::string> expected = {
      {"rt/swarm/pose", "swarm_msgs::msg::dds_::Pose_"},
      {"rt/swarm/reading", "swarm_msgs::msg::dds_::Reading_"},
      {"rt/swarm/measurement", "swarm_msgs::msg::dds_::Measurement_"},
      {"rt/swarm/clock", "swarm_msgs::msg::dds_::Clock_"},
      {"rt/swarm/event", "swarm_msgs::msg::dds_::Event_"},
      {"rt/swarm/group/estimate", "swarm_msgs::msg::dds_::GroupEstimate_"},
      {"rt/swarm/group/state", "swarm_msgs::msg::dds_::GroupState_"},
      {"rt/swarm/group/msg", "swarm_msgs::msg::dds_::GroupMessage_"},
      {"rt/swarm/report", "swarm_msgs::msg::dds_::PublisherReport_"},
      {"rt/swarm/agent_0/pose", dds::kPoseStampedType},
      {"rt/swarm/agent_2/pose", dds::kPoseStampedType},
      {"rt/swarm/agent_1/reading", dds::kTemperatureType}};
  for (const auto& [topic, type] : expected) {
    const auto it = reader.publications.find(topic);
    ASSERT_NE(it, reader.publications.end()) << "no publication of " << topic << " was announced";
    EXPECT_EQ(it->second.type, type) << topic;
    EXPECT_EQ(it->second.representations, std::vector<std::int32_t>{DDS_DATA_REPRESENTATION_XCDR1}) << topic;
  }
  std::size_t group_mirrors = 0;
  for (const auto& [topic, a] : reader.publications) {
    EXPECT_EQ(topic.rfind("rt/swarm/", 0), 0u)
        << topic << " (" << a.type << ", by " << a.identity << ") is not ROS 2's";
    if (topic.find("/group_") != std::string::npos) {
      ++group_mirrors;
      EXPECT_EQ(a.type, dds::kPoseWithCovarianceStampedType) << topic;
      EXPECT_EQ(a.identity, "launcher") << topic;
    }
  }
  EXPECT_GE(group_mirrors, 1u) << "no group estimate mirror was announced";

  // Values against run.db.
  recorder::RunDatabase db(run_dir + "/run.db", recorder::RunDatabase::Mode::ReadOnly);
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint64_t>, std::vector<double>>
      poses;                                                                            // agent, incarnation, step
  std::map<std::pair<std::uint32_t, std::uint64_t>, std::vector<double>> pose_at_time;  // agent, round(t / 1e-6)
  {
    recorder::Query q(db.handle(), "SELECT agent_id, incarnation, step, time_s, x, y, z, heading, group_id FROM poses");
    while (q.next()) {
      const std::vector<double> v = {q.d(3), q.d(4), q.d(5), q.d(6), q.d(7), static_cast<double>(q.i(8))};
      poses[{static_cast<std::uint32_t>(q.i(0)), static_cast<std::uint32_t>(q.i(1)),
             static_cast<std::uint64_t>(q.i(2))}] = v;
      pose_at_time[{static_cast<std::uint32_t>(q.i(0)), static_cast<std::uint64_t>(std::llround(q.d(3) * 1e6))}] = v;
    }
  }
  std::map<std::pair<std::uint32_t, std::uint64_t>, std::vector<double>> readings;  // agent, step (incarnation 0)
  {
    recorder::Query q(db.handle(), "SELECT agent_id, step, value, x, y, dropped FROM readings WHERE incarnation = 0");
    while (q.next())
      readings[{static_cast<std::uint32_t>(q.i(0)), static_cast<std::uint64_t>(q.i(1))}] = {
          q.d(2), q.d(3), q.d(4), static_cast<double>(q.i(5))};
  }
  std::map<std::pair<std::uint64_t, std::uint64_t>, std::vector<double>> estimates;  // group, step
  {
    recorder::Query q(db.handle(), "SELECT group_id, step, cx, cy, value, gx, gy FROM estimates");
    while (q.next())
      estimates[{static_cast<std::uint64_t>(q.i(0)), static_cast<std::uint64_t>(q.i(1))}] = {q.d(2), q.d(3), q.d(4),
                                                                                             q.d(5), q.d(6)};
  }

  Tally pose_t, reading_t, estimate_t, stamped_t, temperature_t, estimate_pose_t;
  for (const auto& p : reader.poses) {
    const auto it = poses.find({p.agent, p.incarnation, p.step});
    if (it == poses.end()) {
      pose_t.none("pose " + std::to_string(p.agent) + "@" + std::to_string(p.step));
      continue;
    }
    const auto& v = it->second;
    pose_t.check(same(p.t, v[0]) && same(p.x, v[1]) && same(p.y, v[2]) && same(p.z, v[3]) && same(p.heading, v[4]) &&
                     static_cast<double>(p.group) == v[5],
                 "pose " + std::to_string(p.agent) + "@" + std::to_string(p.step));
  }
  for (const auto& r : reader.readings) {
    const auto it = readings.find({r.agent, r.step});
    if (it == readings.end()) {
      reading_t.none("reading " + std::to_string(r.agent) + "@" + std::to_string(r.step));
      continue;
    }
    const auto& v = it->second;
    reading_t.check(
        (r.dropped || same(r.value, v[0])) && same(r.x, v[1]) && same(r.y, v[2]) && (r.dropped ? 1.0 : 0.0) == v[3],
        "reading " + std::to_string(r.agent) + "@" + std::to_string(r.step));
  }
  for (const auto& e : reader.estimates) {
    const auto it = estimates.find({e.group, e.step});
    if (it == estimates.end()) {
      estimate_t.none("estimate @" + std::to_string(e.step));
      continue;
    }
    const auto& v = it->second;
    estimate_t.check(
        same(e.cx, v[0]) && same(e.cy, v[1]) && same(e.value, v[2]) && same(e.gx, v[3]) && same(e.gy, v[4]),
        "estimate @" + std::to_string(e.step));
  }
  // Mirrors: paired with the recorded sample by agent (or group) and stamp.
  for (const auto& s : reader.stamped) {
    const auto it = pose_at_time.find({s.agent, static_cast<std::uint64_t>(std::llround(s.t * 1e6))});
    if (it == pose_at_time.end()) {
      stamped_t.none("mirror pose of " + std::to_string(s.agent) + " at " + std::to_string(s.t));
      continue;
    }
    const auto& v = it->second;
    const auto q = dds::yaw_quaternion(v[4]);
    stamped_t.check(s.frame == "swarm" && std::abs(s.t - v[0]) < 1e-9 && same(s.x, v[1]) && same(s.y, v[2]) &&
                        same(s.z, v[3]) && s.qx == 0.0 && s.qy == 0.0 && same(s.qz, q[2]) && same(s.qw, q[3]),
                    "mirror pose of " + std::to_string(s.agent) + " at " + std::to_string(s.t));
  }
  for (const auto& s : reader.temperatures) {
    const auto step = static_cast<std::uint64_t>(std::llround(s.t / kDt));
    const auto it = readings.find({s.agent, step});
    if (it == readings.end()) {
      temperature_t.none("mirror reading of " + std::to_string(s.agent) + "@" + std::to_string(step));
      continue;
    }
    // Var(w) of uniform noise of 5% (30% from step 80) of |z|: positive, at most (0.3 |z|)^2 / 3, and |z| is within 30%
    // of the value.
    temperature_t.check(s.frame == "swarm" && it->second[3] == 0.0 && same(s.value, it->second[0]) &&
                            s.variance > 0.0 && s.variance < 0.07 * s.value * s.value + 1e-9,
                        "mirror reading of " + std::to_string(s.agent) + "@" + std::to_string(step));
  }
  for (const auto& s : reader.estimate_poses) {
    const auto step = static_cast<std::uint64_t>(std::llround(s.t / kDt));
    const auto it = estimates.find({s.group, step});
    if (it == estimates.end()) {
      estimate_pose_t.none("mirror estimate @" + std::to_string(step));
      continue;
    }
    const auto& v = it->second;
    const auto q = dds::yaw_quaternion(std::atan2(v[4], v[3]));
    estimate_pose_t.check(s.frame == "swarm" && same(s.x, v[0]) && same(s.y, v[1]) && same(s.qz, q[2]) &&
                              same(s.qw, q[3]) && s.yaw_var >= 0.0,
                          "mirror estimate @" + std::to_string(step));
  }

  const auto count = [&](const char* sql) { return recorder::scalar(db.handle(), sql); };
  const std::int64_t rec_poses = count("SELECT count(*) FROM poses");
  const std::int64_t rec_readings = count("SELECT count(*) FROM readings");
  const std::int64_t rec_kept_readings = count("SELECT count(*) FROM readings WHERE dropped = 0");
  const std::int64_t rec_estimates = count("SELECT count(*) FROM estimates");
  const json mirrored = summary["dds_naming"]["mirrored"];
  std::cout << "plain ROS 2-typed reader against run.db (received / recorded, values compared, mismatches):\n"
            << "  rt/swarm/pose " << reader.poses.size() << "/" << rec_poses << ", " << pose_t.compared << ", "
            << pose_t.mismatches << "\n"
            << "  rt/swarm/reading " << reader.readings.size() << "/" << rec_readings << ", " << reading_t.compared
            << ", " << reading_t.mismatches << "\n"
            << "  rt/swarm/group/estimate " << reader.estimates.size() << "/" << rec_estimates << ", "
            << estimate_t.compared << ", " << estimate_t.mismatches << "\n"
            << "  mirrors PoseStamped " << reader.stamped.size() << "/" << rec_poses << ", " << stamped_t.compared
            << ", " << stamped_t.mismatches << "\n"
            << "  mirrors Temperature " << reader.temperatures.size() << "/" << rec_kept_readings << ", "
            << temperature_t.compared << ", " << temperature_t.mismatches << "\n"
            << "  mirrors PoseWithCovarianceStamped " << reader.estimate_poses.size() << "/" << rec_estimates << ", "
            << estimate_pose_t.compared << ", " << estimate_pose_t.mismatches << "\n"
            << "  launcher mirrored " << mirrored.dump() << "\n";
  for (const auto* t : {&pose_t, &reading_t, &estimate_t, &stamped_t, &temperature_t, &estimate_pose_t}) {
    EXPECT_GT(t->compared, 0u);
    EXPECT_EQ(t->mismatches, 0u) << t->first;
    EXPECT_EQ(t->unmatched, 0u) << t->first;
  }
  // The launcher mirrored every recorded sample (it reads them as the recorder does, keeping all).
  EXPECT_EQ(mirrored["poses"].get<std::int64_t>(), rec_poses);
  EXPECT_EQ(mirrored["readings"].get<std::int64_t>(), rec_kept_readings);
  EXPECT_EQ(mirrored["estimates"].get<std::int64_t>(), rec_estimates);
  EXPECT_TRUE(processes_mentioning(run_dir).empty()) << "processes of the run are left";
}

TEST(Ros2Naming, ARunWithoutRos2KeepsSwarmsTopicAndTypeNamesAndMirrorsNothing) {
  const std::string dir = fresh_dir("ros2-off");
  std::filesystem::create_directories(dir);
  const runtime::DomainLease lease;
  PlainRos2Reader reader(static_cast<dds_domainid_t>(lease.domain()));
  const int rc = run_while_reading(reader,
                                   {bin("swarm"), "run", "bowl", "--max-steps", "20", "--domain",
                                    std::to_string(lease.domain()), "--quiet", "--json", "--out", dir + "/run"},
                                   dir + "/run.out");
  const std::string out = Child{0, dir + "/run.out"}.output();
  ASSERT_TRUE(rc == 0 || rc == 1) << "exit " << rc << ": " << out;
  const json summary = json::parse(out, nullptr, false);
  ASSERT_TRUE(summary.is_object()) << out;
  EXPECT_EQ(summary["dds_naming"]["naming"], "swarm");
  ASSERT_TRUE(reader.publications.count("swarm/pose")) << "no publication of swarm/pose was announced";
  EXPECT_EQ(reader.publications["swarm/pose"].type, "swarm::msg::Pose");
  EXPECT_EQ(reader.publications["swarm/reading"].type, "swarm::msg::Reading");
  for (const auto& [topic, a] : reader.publications)
    EXPECT_NE(topic.rfind("rt/", 0), 0u) << topic << " in a run of swarm naming";
  EXPECT_TRUE(reader.poses.empty() && reader.stamped.empty()) << "a swarm-named run reached the ROS 2-named readers";
  EXPECT_TRUE(processes_mentioning(dir + "/run").empty()) << "processes of the run are left";
}
