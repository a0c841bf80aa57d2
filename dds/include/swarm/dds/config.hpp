#pragma once
// Which Cyclone DDS configuration a swarm process uses. The default is the shipped
// deploy/cyclonedds.xml (loopback only, no multicast, unicast peers); --dds-config or
// CYCLONEDDS_URI override it.
#include <optional>
#include <string>

namespace swarm::dds {

// Decides the config (explicit flag > CYCLONEDDS_URI > `default_path`, the shipped file) and
// exports CYCLONEDDS_URI so that the DDS domain this process creates (and any child it starts)
// uses it. Returns the URI. Throws std::runtime_error when a named file does not exist.
std::string use_config(const std::optional<std::string>& explicit_path, const std::string& default_path);

}  // namespace swarm::dds
