#pragma once
// What a participant has discovered of the DDS domain (the DCPSSubscription and DCPSPublication
// built-in topics): who reads and writes which topic, under which identity. The start-up gates
// use it: the field service waits for outside observers (`observers:`, swarm run --observers) and
// for the writers of external agents (`agents.external`); each agent waits until its own writers
// have matched the observers' readers (docs/INTEROP.md, "Joining from the start").
//
// Every swarm process announces its identity ("agent-3", "coordinator-3", "field_service",
// "recorder", "launcher") in the USER_DATA of its readers and writers (dds::ParticipantOptions::identity);
// a participant none of whose endpoints carries one of the run's identities is from outside.
#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace swarm::dds {

struct DiscoveredEndpoint {
  std::string participant;  // the participant's GUID, as hex
  std::string topic;
  std::string identity;                 // its USER_DATA ("" when none)
  std::vector<std::string> partitions;  // empty: the default partition
  bool reliable = false;
  std::string guid;  // the endpoint's own GUID, as hex
};

class DomainDiscovery {
 public:
  // Built-in readers in `participant` (deleted with it, or by the destructor).
  explicit DomainDiscovery(dds_entity_t participant);
  ~DomainDiscovery();
  DomainDiscovery(const DomainDiscovery&) = delete;
  DomainDiscovery& operator=(const DomainDiscovery&) = delete;

  // Takes what discovery has learnt since the last call (new endpoints, endpoints gone).
  void update();
  const std::map<dds_instance_handle_t, DiscoveredEndpoint>& readers() const { return readers_; }
  const std::map<dds_instance_handle_t, DiscoveredEndpoint>& writers() const { return writers_; }

 private:
  dds_entity_t sub_reader_ = 0, pub_reader_ = 0;
  std::map<dds_instance_handle_t, DiscoveredEndpoint> readers_, writers_;
};

// Is `identity` one of the run's processes (agent-N, coordinator-N, field_service, recorder,
// launcher; wire::parse_identity)? A tool's ("tool-NAME") is not: it may be an observer.
bool is_run_identity(const std::string& identity);

// Does a reader in `partitions` (empty: the default partition; wildcards allowed) read what a
// writer in `partition` ("" = default) writes?
bool partitions_match(const std::vector<std::string>& partitions, const std::string& partition);

// The GUIDs (hex) of the readers that `writer` has matched.
std::set<std::string> matched_reader_guids(dds_entity_t writer);
// The identities (USER_DATA, "" for none) of the readers that `writer` has matched, local ones
// included.
std::set<std::string> matched_reader_identities(dds_entity_t writer);

// One of our writers that outside observers may read: its topic, its partition ("" = default).
struct ObservedWriter {
  std::string topic;
  std::string partition;
  dds_entity_t writer = 0;
};

// The outside participants that a DomainDiscovery knows of (those none of whose endpoints
// announces a run identity and that have a reader), split into the ready ones and the others with
// what they lack. Ready: a reliable reader of swarm/pose in the default partition, and each of its
// readers of a topic in `ours` (in a matching partition) matched by our writer of it. `whose`
// names our side in the lacks ("the world", "agent 3").
struct ObserversStatus {
  std::vector<std::string> ready;                // participants (GUID hex)
  std::map<std::string, std::string> not_ready;  // participant -> what it lacks
};
ObserversStatus observers_status(const DomainDiscovery& d, const std::vector<ObservedWriter>& ours,
                                 const std::string& whose);

}  // namespace swarm::dds
