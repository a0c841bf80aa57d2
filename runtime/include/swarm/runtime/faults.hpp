#pragma once
// A process's side of fault injection (docs/FAULTS.md): `--faults FILE` names a ProcessFaults
// JSON file (written by `swarm run` into RUN_DIR/faults/<process>.json) that this process
// watches; on every change it installs the file's transport rules into swarm_dds (drop, delay,
// partition) and its clock offset into runtime::wall_seconds (skew). A missing file means no
// faults. Started by apply_process_flags.
#include <string>

namespace swarm::runtime {

// Starts the watcher thread (once per process; later calls change nothing). Polls every 100 ms.
void watch_fault_file(const std::string& path);
// Reads and applies the file once, now; false (and `error` set) if it exists but is malformed.
bool apply_fault_file(const std::string& path, std::string* error = nullptr);
// Seconds added to the wall clock by a skew fault (0 without one).
double clock_offset_s();

}  // namespace swarm::runtime
