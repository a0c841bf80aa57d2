#pragma once
// Shared by the namespace and container modes (netns.cpp, container.cpp): the run prefix, and who
// owns a run's state file.
#include <sys/types.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace swarm::isolation {

// "swarm-" + 6 random hex digits.
std::string random_prefix();

// The start time of a process (field 22 of /proc/PID/stat, clock ticks since boot): a pid and its
// start time name one process, even after the pid is reused. 0 when there is no such process.
std::uint64_t process_start_time(pid_t pid);

// Writes a run's state file atomically (PATH.tmp, then a rename), with this process as its owner
// (owner_pid, owner_start). Throws std::runtime_error naming the file.
void write_state_file(const std::string& path, nlohmann::json state);

// The state files (*.json with a "prefix") in `dir`, and whether each one's owner still runs.
struct StateFile {
  std::string path;
  nlohmann::json state;
  pid_t owner_pid = 0;
  bool owner_alive = false;  // the same pid and the same start time
};
std::vector<StateFile> read_state_files(const std::string& dir);

}  // namespace swarm::isolation
