#pragma once
// What the world's participant has discovered of the DDS domain (the DCPSSubscription and
// DCPSPublication built-in topics): who reads and writes which topic, under which identity. The
// field service's start-up uses it to wait for outside observers (`observers:`, swarm run
// --observers) and for the writers of external agents (`agents.external`), docs/INTEROP.md.
//
// Every swarm process announces its identity ("agent-3", "field_service", "recorder",
// "launcher") in the USER_DATA of its readers and writers (dds::ParticipantOptions::identity);
// a participant none of whose endpoints carries one of the run's identities is from outside.
#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace swarm::field {

struct DiscoveredEndpoint {
  std::string participant;              // the participant's GUID, as hex
  std::string topic;
  std::string identity;                 // its USER_DATA ("" when none)
  std::vector<std::string> partitions;  // empty: the default partition
  bool reliable = false;
  std::string guid;                     // the endpoint's own GUID, as hex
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

// Is `identity` one of the run's processes (agent-N, field_service, recorder, launcher)?
bool is_run_identity(const std::string& identity);

// Does a reader in `partitions` (empty: the default partition; wildcards allowed) read what a
// writer in `partition` ("" = default) writes?
bool partitions_match(const std::vector<std::string>& partitions, const std::string& partition);

// The GUIDs (hex) of the readers that `writer` has matched.
std::set<std::string> matched_reader_guids(dds_entity_t writer);

}  // namespace swarm::field
