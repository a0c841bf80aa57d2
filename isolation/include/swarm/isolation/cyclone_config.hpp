#pragma once
// The Cyclone DDS configuration of one isolated process (a network namespace here, a container
// for compose): the shipped deploy/cyclonedds.xml with its interface, its unicast peers and its
// participant-index range replaced, so that every other setting (no multicast, DontRoute,
// DomainGain, the 5 s lease, tracing) stays exactly the shipped one. The file is read and written
// as XML (tinyxml2), element by element.
#include <string>
#include <vector>

namespace swarm::isolation {

struct CycloneSettings {
  std::string interface = "eth0";  // the namespace's (or container's) one network interface
  std::vector<std::string> peers;  // unicast peers: addresses or host names
  // One process per namespace or container: every process gets participant index 0 of its own
  // address, so a few indices (for a tool run beside it, e.g. ddsperf) are enough. Unicast
  // discovery sends every announcement to every index's port of every peer, so this is the
  // traffic knob.
  int max_participant_index = 3;
  // Discovery (SPDP) by multicast on `interface` instead of unicast peers (a container's own
  // network, where the other containers' names resolve only once they have started): the
  // interface is marked multicast-capable, AllowMulticast becomes "spdp" (the data stays
  // unicast) and `peers` must be empty.
  bool multicast_discovery = false;
};

// `base_xml` is the text of deploy/cyclonedds.xml. Throws std::runtime_error if it is not XML or
// lacks an element to replace (Domain/General/Interfaces/NetworkInterface, Domain/Discovery/Peers,
// Domain/Discovery/MaxAutoParticipantIndex, and with multicast discovery Domain/General/AllowMulticast),
// std::invalid_argument for a bad interface, peer or index.
std::string cyclone_config(const std::string& base_xml, const CycloneSettings& s);

// The inline form of a config, as CYCLONEDDS_URI takes it: its <CycloneDDS> element on one line,
// without the XML declaration and comments. Throws std::runtime_error if it is not XML.
std::string inline_cyclone_config(const std::string& xml);

// Reads a file into a string (throws std::runtime_error naming the file).
std::string read_text_file(const std::string& path);

}  // namespace swarm::isolation
