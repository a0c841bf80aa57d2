#pragma once
// Which Cyclone DDS configuration a swarm process uses. The default is the shipped
// deploy/cyclonedds.xml (loopback only, no multicast, unicast peers); --dds-config or
// CYCLONEDDS_URI override it.
#include <optional>
#include <string>

namespace swarm::dds {

// Decides the config (explicit flag > CYCLONEDDS_URI > `default_path`, the shipped file) and
// returns its URI, changing nothing. Throws std::runtime_error when a named file does not exist.
std::string resolve_config(const std::optional<std::string>& explicit_path, const std::string& default_path);

// resolve_config, then exports CYCLONEDDS_URI so that the DDS domain this process creates uses
// it: for a process that runs one run (the agent, the field service, the recorder); a process
// that starts runs passes each run's config explicitly instead (ParticipantOptions::config).
std::string use_config(const std::optional<std::string>& explicit_path, const std::string& default_path);

// What a run of `processes` DDS participants in a domain of their own changes in the shipped
// config: a CYCLONEDDS_URI fragment ("<Discovery>...</Discovery>..."), appended after the file.
// * MaxAutoParticipantIndex = processes + 8: unicast discovery sends every announcement to every
//   index's port, so 250 indices for a 16-process run is 15x the traffic it needs.
// * The heartbeat interval of the run's size (heartbeat_ms_for_processes) instead of the shipped
//   1 s, which suits no size well: a discovery packet that arrives before its sender is known is
//   repaired only at the next heartbeat, so 1 s costs a small run 1-2 s of start-up and, now and
//   then, a 1 s stall in its first steps; 100 ms makes a large one collapse (README "Performance").
// * Above kLargeRunProcesses, a participant lease that grows with the run (lease_for_processes)
//   and one receive thread per process. Measured (README "Performance", docs/ARCHITECTURE.md):
//   with the 5 s lease, 128 processes started at once never all match, because SPDP and
//   liveliness go out every 4 s to every peer (N^2 datagrams) and a process that waits more than
//   5 s for the CPU lets its peers' leases expire, which deletes and rediscovers them.
std::string sizing_fragment(int processes);
// Only the heartbeat, lease and receive-thread part: for configs whose index range is set
// elsewhere (one process per network namespace).
std::string timing_fragment(int processes);
constexpr int kLargeRunProcesses = 48;
// The participant lease in seconds of a run of `processes`: 5 up to kLargeRunProcesses, then
// processes / 6, at most 30.
int lease_for_processes(int processes);
// The discovery heartbeat interval in ms of a run of `processes`: Cyclone's 100 up to 20
// processes, then growing as processes^2 (576 at 48), 4000 above kLargeRunProcesses.
// Measured with swarm run, lock-step (ready = every agent has seen every other's pose): 16
// agents 0.65-0.71 s at 100 ms, 1.0 s at 250 ms, 2.4-3.4 s at 1 s; 32 agents 3.1-3.4 s at 100 ms,
// 2.8-3.1 s at 250 ms, 5.1-5.3 s at 1 s; 64 agents 22-24 s at 250 ms, 13.3-13.8 s at 1 s,
// 12.6-12.8 s at 4 s.
int heartbeat_ms_for_processes(int processes);

}  // namespace swarm::dds
