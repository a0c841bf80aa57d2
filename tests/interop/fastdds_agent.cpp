// swarm-fastdds-agent: a Fast DDS 2.9 program that takes the place of one agent of a lock-step
// run (the scenario's agents.external), with nothing but the IDL (fastddsgen) and the shipped
// profile: what a robot or a ROS 2 node does (docs/INTEROP.md, "An external agent").
//
//   swarm-fastdds-agent --profile deploy/fastdds.xml --domain D --id K --start X,Y[,Z]
//                       [--velocity VX,VY[,VZ]] [--ready FILE] [--report FILE] [--participant-id I]
//                       [--wait-recorder S]
//
// It announces itself as "agent-K" (USER_DATA of its writers: swarm's readers accept agent K's
// poses and measurements only from that identity). With --wait-recorder it waits (at most S
// seconds) until its measurement writer has matched the recorder's reader (the reader announced
// as "recorder"): measurements are volatile, and one written before the writer matched a reader
// never reaches it; only this process knows its writers' matches (the world's recorder gate
// waits for the recorder's side). It publishes its step-0 pose at --start, and then
// acts as swarm's agents do in lock-step: once the clock is past its last step and the reading of
// its last pose is in (swarm/reading, partition agent.K; a lost one comes as a marker), it moves
// by --velocity (per step) and publishes the pose of the next step; every reading becomes a
// measurement. On the stop clock it publishes its PublisherReport (the recorder's loss check) and
// exits. Exit code: 0 after the stop clock, 1 on a failure, 2 on bad arguments, 3 no world.
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

#include "fastdds_common.hpp"
#include "swarmPubSubTypes.h"

namespace {
using namespace swarm::interop;
namespace sm = swarm::msg;
using Octets = std::vector<eprosima::fastrtps::rtps::octet>;

struct Args {
  std::string profile, ready, report;
  int participant_id = -1, domain = -1;
  long id = -1;
  double wait_recorder_s = 0.0;
  std::vector<double> start, velocity = {0.0, 0.0, 0.0};
};

std::vector<double> point(const std::string& k, const std::string& v) {
  std::vector<double> p;
  std::stringstream s(v);
  std::string x;
  while (std::getline(s, x, ',')) p.push_back(std::stod(x));
  if (p.size() < 2 || p.size() > 3) throw std::invalid_argument(k + " needs X,Y or X,Y,Z, got " + v);
  p.resize(3, 0.0);
  return p;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(k + " needs a value");
    const std::string v = argv[++i];
    if (k == "--profile")
      a.profile = v;
    else if (k == "--domain")
      a.domain = std::stoi(v);
    else if (k == "--participant-id")
      a.participant_id = std::stoi(v);
    else if (k == "--id")
      a.id = std::stol(v);
    else if (k == "--start")
      a.start = point(k, v);
    else if (k == "--velocity")
      a.velocity = point(k, v);
    else if (k == "--ready")
      a.ready = v;
    else if (k == "--report")
      a.report = v;
    else if (k == "--wait-recorder")
      a.wait_recorder_s = std::stod(v);
    else
      throw std::invalid_argument("unknown option " + k);
  }
  if (a.profile.empty() || a.domain < 0 || a.id < 0 || a.start.empty())
    throw std::invalid_argument("--profile, --domain, --id and --start are required");
  return a;
}

// What the listeners hand to the main loop.
struct Inbox {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<sm::Clock> clocks;
  std::vector<sm::Reading> readings;
  void notify() { cv.notify_all(); }
};

template <class PubSub>
class Into : public fdds::DataReaderListener {
 public:
  Into(Inbox& in, std::vector<typename PubSub::type>& q) : in_(in), q_(q) {}
  void on_data_available(fdds::DataReader* r) override {
    typename PubSub::type s;
    fdds::SampleInfo info;
    bool any = false;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) {
        std::lock_guard<std::mutex> l(in_.mu);
        q_.push_back(s);
        any = true;
      }
    if (any) in_.notify();
  }

 private:
  Inbox& in_;
  std::vector<typename PubSub::type>& q_;
};

// Which readers announced as "recorder" read swarm/measurement (discovery), and which readers
// our measurement writer has matched: the recorder can take our measurements once both hold.
class RecorderMatch : public fdds::DomainParticipantListener {
 public:
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    const auto& d = info.info;
    const auto& u = d.m_qos.m_userData.data_vec();
    if (d.topicName().to_string() != "swarm/measurement" || std::string(u.begin(), u.end()) != "recorder") return;
    std::lock_guard<std::mutex> l(mu_);
    const fdds::InstanceHandle_t h(d.guid());
    if (info.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::REMOVED_READER)
      recorder_.erase(h);
    else
      recorder_.insert(h);
  }
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& info) override {
    std::lock_guard<std::mutex> l(mu_);
    if (info.current_count_change > 0)
      matched_.insert(info.last_subscription_handle);
    else if (info.current_count_change < 0)
      matched_.erase(info.last_subscription_handle);
  }
  bool matched() {
    std::lock_guard<std::mutex> l(mu_);
    return std::any_of(recorder_.begin(), recorder_.end(), [&](const auto& h) { return matched_.count(h) > 0; });
  }

 private:
  std::mutex mu_;
  std::set<fdds::InstanceHandle_t> recorder_, matched_;
};

template <class PubSub>
fdds::Topic* topic(fdds::DomainParticipant* p, const char* name) {
  fdds::TypeSupport type(new PubSub());
  type.register_type(p);
  fdds::Topic* t = p->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error(std::string("cannot create topic ") + name);
  return t;
}

int run(const Args& a) {
  const auto id = static_cast<std::uint32_t>(a.id);
  const std::string identity = "agent-" + std::to_string(id);
  fdds::DomainParticipant* p = join(a.profile, a.domain, a.participant_id);
  RecorderMatch recorder;
  // Not data_on_readers: that status would go to this listener instead of the readers' own.
  p->set_listener(&recorder, fdds::StatusMask::all() >> fdds::StatusMask::data_on_readers());
  // Writers: swarm's own QoS (dds/src/topics.cpp), the agent's identity in USER_DATA.
  fdds::Publisher* pub = p->create_publisher(p->get_default_publisher_qos());
  const auto writer = [&](fdds::Topic* t, const TopicQos& q, fdds::DataWriterListener* l = nullptr) {
    fdds::DataWriterQos wq = writer_qos(pub->get_default_datawriter_qos(), q);
    wq.user_data().data_vec(Octets(identity.begin(), identity.end()));
    fdds::DataWriter* w = pub->create_datawriter(t, wq, l);
    if (!w) throw std::runtime_error("cannot create a writer of " + t->get_name());
    return w;
  };
  fdds::DataWriter* poses = writer(topic<sm::PosePubSubType>(p, "swarm/pose"), {Durability::TransientLocal, 8});
  fdds::DataWriter* measurements =
      writer(topic<sm::MeasurementPubSubType>(p, "swarm/measurement"), {Durability::Volatile, 32}, &recorder);
  fdds::DataWriter* reports =
      writer(topic<sm::PublisherReportPubSubType>(p, "swarm/report"), {Durability::TransientLocal, 1});
  // Readers: the world's clock, and this agent's readings (its own partition agent.K).
  Inbox in;
  Into<sm::ClockPubSubType> on_clock(in, in.clocks);
  Into<sm::ReadingPubSubType> on_reading(in, in.readings);
  fdds::Subscriber* sub = p->create_subscriber(p->get_default_subscriber_qos());
  fdds::SubscriberQos mine = p->get_default_subscriber_qos();
  mine.partition().push_back(("agent." + std::to_string(id)).c_str());
  fdds::Subscriber* own = p->create_subscriber(mine);
  const auto reader_of = [&](fdds::Subscriber* s, fdds::Topic* t, const TopicQos& q, fdds::DataReaderListener* l) {
    fdds::DataReaderQos rq = reader_qos(s->get_default_datareader_qos(), q);
    rq.user_data().data_vec(Octets(identity.begin(), identity.end()));
    if (!s->create_datareader(t, rq, l)) throw std::runtime_error("cannot create a reader of " + t->get_name());
  };
  reader_of(sub, topic<sm::ClockPubSubType>(p, "swarm/clock"), {Durability::TransientLocal, 8}, &on_clock);
  reader_of(own, topic<sm::ReadingPubSubType>(p, "swarm/reading"), {Durability::TransientLocal, 16}, &on_reading);

  sm::Pose pose;
  pose.agent_id(id);
  pose.incarnation(0);
  pose.step(0);
  pose.time_s(0.0);
  pose.position(sm::Vec3());
  pose.position().x(a.start[0]);
  pose.position().y(a.start[1]);
  pose.position().z(a.start[2]);
  pose.velocity().x(a.velocity[0]);
  pose.velocity().y(a.velocity[1]);
  pose.velocity().z(a.velocity[2]);
  pose.mode(sm::MODE_INDIVIDUAL);
  std::uint64_t poses_written = 0, measurements_written = 0, readings = 0, dropped = 0;
  const auto publish_pose = [&] {
    if (!poses->write(&pose)) throw std::runtime_error("writing a pose failed");
    ++poses_written;
  };
  if (!a.ready.empty()) std::ofstream(a.ready) << "ready\n";
  if (a.wait_recorder_s > 0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.wait_recorder_s);
    while (!g_stop && !recorder.matched() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!recorder.matched())
      std::cerr << "swarm-fastdds-agent: the recorder's measurement reader is not matched after " << a.wait_recorder_s
                << " s; going on\n";
  }
  publish_pose();  // step 0: the world waits for it
  std::cerr << "swarm-fastdds-agent: agent " << id << " in domain " << a.domain << " at step 0\n";

  std::uint64_t clock_step = 0, replied_through = 0, acted = 0;
  double dt = 0.1;
  bool stop = false;
  std::string reason;
  auto last_heard = std::chrono::steady_clock::now();
  while (!g_stop && !stop) {
    std::vector<sm::Clock> clocks;
    std::vector<sm::Reading> got;
    {
      std::unique_lock<std::mutex> l(in.mu);
      in.cv.wait_for(l, std::chrono::milliseconds(50), [&] { return !in.clocks.empty() || !in.readings.empty(); });
      clocks.swap(in.clocks);
      got.swap(in.readings);
    }
    if (!clocks.empty() || !got.empty()) last_heard = std::chrono::steady_clock::now();
    for (const auto& c : clocks) {
      clock_step = std::max<std::uint64_t>(clock_step, c.step());
      dt = c.dt();
      if (c.stop()) {
        stop = true;
        reason = c.reason();
      }
    }
    for (const auto& r : got) {
      if (r.agent_id() != id || r.incarnation() != 0) continue;
      replied_through = std::max<std::uint64_t>(replied_through, r.step() + 1);
      ++readings;
      if (r.dropped()) {
        ++dropped;
        continue;
      }
      sm::Measurement m;  // the reading as this agent's measurement (its peers' field samples)
      m.agent_id(id);
      m.step(r.step());
      m.position(r.position());
      m.value(r.value());
      m.noise_variance(0.0);
      if (!measurements->write(&m)) throw std::runtime_error("writing a measurement failed");
      ++measurements_written;
    }
    // Lock-step: act at the world's step once the reply to the last pose is in.
    while (!stop && clock_step > acted && replied_through > acted) {
      ++acted;
      pose.step(acted);
      pose.time_s(static_cast<double>(acted) * dt);
      pose.position().x(pose.position().x() + a.velocity[0]);
      pose.position().y(pose.position().y() + a.velocity[1]);
      pose.position().z(pose.position().z() + a.velocity[2]);
      publish_pose();
    }
    if (std::chrono::steady_clock::now() - last_heard > std::chrono::seconds(90)) {
      std::cerr << "swarm-fastdds-agent: no clock or reading for 90 s\n";
      break;
    }
  }
  // The recorder's loss check counts what each process says it wrote.
  sm::PublisherReport rep;
  rep.process(identity);
  rep.pid(static_cast<std::uint32_t>(::getpid()));
  using Count =
      std::tuple<const char*, std::uint64_t, std::uint64_t, std::uint64_t>;  // topic, written, received, dropped
  for (const auto& [t, w, r, d] : std::vector<Count>{{"swarm/pose", poses_written, 0, 0},
                                                     {"swarm/measurement", measurements_written, 0, 0},
                                                     {"swarm/reading", 0, readings, dropped}}) {
    sm::TopicCount c;
    c.topic(t);
    c.written(w);
    c.received(r);
    c.dropped(d);
    rep.counts().push_back(c);
  }
  if (!reports->write(&rep)) throw std::runtime_error("writing the publisher report failed");
  for (fdds::DataWriter* w : {poses, measurements, reports})
    (void)w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  if (!a.report.empty())
    std::ofstream(a.report) << "{\"agent\": " << id << ", \"steps\": " << acted << ", \"poses\": " << poses_written
                            << ", \"measurements\": " << measurements_written << ", \"readings\": " << readings
                            << ", \"stopped\": " << (stop ? "true" : "false") << ", \"reason\": \"" << reason
                            << "\"}\n";
  std::cerr << "swarm-fastdds-agent: agent " << id << " " << (stop ? "stopped (" + reason + ")" : "gave up")
            << " at step " << acted << ", " << poses_written << " poses, " << measurements_written << " measurements\n";
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  return stop ? 0 : (g_stop ? 1 : 3);
}

}  // namespace

int main(int argc, char** argv) { return swarm::interop::program_main("swarm-fastdds-agent", argc, argv, parse, run); }
