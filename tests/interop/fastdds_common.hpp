#pragma once
// What the Fast DDS programs (swarm-fastdds-reader, -writer, -agent) share: their main, a Fast DDS 2.9 participant made
// from the shipped profile (deploy/fastdds.xml) alone, and the QoS of swarm's topics written out in Fast DDS terms
// (docs/INTEROP.md, "QoS per topic"; dds/src/topics.cpp is the source).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <csignal>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

namespace swarm::interop {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

inline volatile std::sig_atomic_t g_stop = 0;
inline void on_signal(int) { g_stop = 1; }
inline void install_stop_handlers() {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
}

// The main of each program: stop handlers, then `parse(argc, argv)` (exit 2 when it throws: bad
// arguments) and `run(args)` (its exit code; 1 when it throws), errors on stderr after `name`.
template <class Parse, class Run>
int program_main(const char* name, int argc, char** argv, Parse parse, Run run) {
  install_stop_handlers();
  decltype(parse(argc, argv)) a;
  try {
    a = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
  try {
    return run(a);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}

// A participant in `domain` with the profile "swarm_participant" of the XML file `profile`, and
// the participant id `participant_id` in place of the profile's when it is >= 0 (each observer
// needs one of its own: deploy/fastdds.xml).
inline fdds::DomainParticipant* join(const std::string& profile, int domain, int participant_id = -1) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profile) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(profile + ": not a Fast DDS profile file");
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("swarm_participant", qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(profile + ": no participant profile named swarm_participant");
  if (participant_id >= 0) qos.wire_protocol().participant_id = participant_id;
  fdds::DomainParticipant* p = factory->create_participant(domain, qos);
  if (!p)
    throw std::runtime_error("cannot create a participant in domain " + std::to_string(domain) + " from " + profile);
  return p;
}

// swarm's topics are all reliable; each is transient-local or volatile, with KEEP_LAST(depth) or
// KEEP_ALL history (depth 0).
enum class Durability { Volatile, TransientLocal };
struct TopicQos {
  Durability durability;
  int depth;
};

// A reader that misses nothing it can get: reliable, the topic's durability (a transient-local
// reader would not match a volatile writer), KEEP_ALL like swarm's recorder, no resource limits.
inline fdds::DataReaderQos reader_qos(fdds::DataReaderQos q, const TopicQos& t) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind =
      t.durability == Durability::TransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_samples = 0;  // 0: unlimited
  q.resource_limits().max_instances = 0;
  q.resource_limits().max_samples_per_instance = 0;
  return q;
}

// A writer with exactly the QoS of swarm's own writers of the topic.
inline fdds::DataWriterQos writer_qos(fdds::DataWriterQos q, const TopicQos& t) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(1, 0);
  q.durability().kind =
      t.durability == Durability::TransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = t.depth <= 0 ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  if (t.depth > 0) q.history().depth = t.depth;
  q.resource_limits().max_samples = 0;
  q.resource_limits().max_instances = 0;
  q.resource_limits().max_samples_per_instance = 0;
  q.writer_data_lifecycle().autodispose_unregistered_instances = true;
  // Heartbeats every 100 ms, not Fast DDS's 3 s: a sample that reaches a Cyclone reader before that
  // reader has discovered the writer is dropped, and a transient-local one is sent again only after
  // the writer's next heartbeat (docs/INTEROP.md, "An external agent"). Measured with the external
  // agent: the recorder
  // had its step-0 pose 2.6-3.0 s after start-up with 3 s, 0.08-1.03 s with 100 ms.
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  return q;
}

}  // namespace swarm::interop
