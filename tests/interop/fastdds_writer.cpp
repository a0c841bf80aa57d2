// swarm-fastdds-writer: a Fast DDS 2.9 program that writes into a swarm run from outside, with
// nothing but the IDL (fastddsgen) and the shipped profile: N events on swarm/event from source
// SOURCE (component "fastdds", kind "interop_probe", detail {"n": i}), then the PublisherReport
// that tells swarm's recorder how many it wrote (so that the run's completeness check counts
// them as complete). Both with swarm's own QoS (transient-local, so a recorder that matches
// later still gets them). Stays until SIGTERM, so that readers that match late get them.
//
//   swarm-fastdds-writer --profile deploy/fastdds.xml --domain D --events N --source SOURCE
//                        [--ready FILE] [--participant-id I]
#include <unistd.h>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <thread>

#include "fastdds_common.hpp"
#include "swarmPubSubTypes.h"

namespace {
using namespace swarm::interop;
namespace sm = swarm::msg;

struct Args {
  std::string profile, ready;
  int participant_id = -1;
  int domain = -1, events = 3;
  std::uint32_t source = 0;
};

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
    else if (k == "--events")
      a.events = std::stoi(v);
    else if (k == "--source")
      a.source = static_cast<std::uint32_t>(std::stoul(v));
    else if (k == "--ready")
      a.ready = v;
    else
      throw std::invalid_argument("unknown option " + k);
  }
  if (a.profile.empty() || a.domain < 0 || a.events < 0)
    throw std::invalid_argument("--profile and --domain are required");
  return a;
}

// The identity swarm's readers accept its samples by (docs/SECURITY.md): a tool, which writes
// events under a source id of its own and a report under this name.
const std::string kIdentity = "tool-fastdds";

template <class PubSub>
fdds::DataWriter* writer(fdds::DomainParticipant* p, fdds::Publisher* pub, const char* name, const TopicQos& q) {
  fdds::TypeSupport type(new PubSub());
  type.register_type(p);
  fdds::Topic* topic = p->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error(std::string("cannot create topic ") + name);
  fdds::DataWriterQos wq = writer_qos(pub->get_default_datawriter_qos(), q);
  wq.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(kIdentity.begin(), kIdentity.end()));
  fdds::DataWriter* w = pub->create_datawriter(topic, wq);
  if (!w) throw std::runtime_error(std::string("cannot create a writer of ") + name);
  return w;
}

int run(const Args& a) {
  fdds::DomainParticipant* p = join(a.profile, a.domain, a.participant_id);
  fdds::Publisher* pub = p->create_publisher(p->get_default_publisher_qos());
  // dds/src/topics.cpp: swarm/event transient-local KEEP_ALL, swarm/report transient-local depth 1.
  fdds::DataWriter* events = writer<sm::EventPubSubType>(p, pub, "swarm/event", {Durability::TransientLocal, 0});
  fdds::DataWriter* reports =
      writer<sm::PublisherReportPubSubType>(p, pub, "swarm/report", {Durability::TransientLocal, 1});
  for (int i = 0; i < a.events; ++i) {
    sm::Event e;
    e.source_id(a.source);
    e.seq(static_cast<std::uint64_t>(i));
    e.component("fastdds");
    e.kind("interop_probe");
    e.severity(0);
    e.detail("{\"n\":" + std::to_string(i) + "}");
    if (events->write(&e) != true) throw std::runtime_error("writing an event failed");
  }
  sm::PublisherReport r;
  r.process(kIdentity);  // the report names the process as its writers announce it
  r.pid(static_cast<std::uint32_t>(::getpid()));
  sm::TopicCount c;
  c.topic("swarm/event");
  c.written(static_cast<std::uint64_t>(a.events));
  r.counts().push_back(c);
  if (reports->write(&r) != true) throw std::runtime_error("writing the publisher report failed");
  if (!a.ready.empty()) std::ofstream(a.ready) << "ready\n";
  std::cerr << "swarm-fastdds-writer: wrote " << a.events << " events and a report in domain " << a.domain << "\n";
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return swarm::interop::program_main("swarm-fastdds-writer", argc, argv, parse, run); }
