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

// What a run of `processes` DDS participants in a domain of their own changes in the shipped
// config: a CYCLONEDDS_URI fragment ("<Discovery>...</Discovery>..."), appended after the file.
// * MaxAutoParticipantIndex = processes + 8: unicast discovery sends every announcement to every
//   index's port, so 250 indices for a 16-process run is 15x the traffic it needs.
// * Above kLargeRunProcesses, a participant lease that grows with the run (lease_for_processes)
//   and, on top of the shipped 1 s heartbeat, a 4 s one with one receive thread per process.
//   Measured (README "Performance", docs/ARCHITECTURE.md): with the 5 s lease, 128 processes
//   started at once never all match, because SPDP and liveliness go out every 4 s to every peer
//   (N^2 datagrams) and a process that waits more than 5 s for the CPU lets its peers' leases
//   expire, which deletes and rediscovers them.
std::string sizing_fragment(int processes);
// Only the large-run part ("" up to kLargeRunProcesses): for configs whose index range is set
// elsewhere (one process per network namespace).
std::string large_run_fragment(int processes);
constexpr int kLargeRunProcesses = 48;
// The participant lease in seconds of a run of `processes`: 5 up to kLargeRunProcesses, then
// processes / 6, at most 30.
int lease_for_processes(int processes);

}  // namespace swarm::dds
