#pragma once
// Before a run starts anything: its folder (--out) must be writable and hold the run's estimated
// size, else the run is refused with exit 2 (docs/RECORDING.md, "Disk space").
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace swarm::launcher {

// The estimate: run.db grows by the rows of every agent-step (a pose, a reading and a
// measurement with their indexes, and the step's share of the clock and events), the logs and
// reports by a few lines per agent-step; the WAL (up to SQLite's 1000-page checkpoint), the
// pictures and the logs' start-up lines are fixed. Measured on bowl (docs/RECORDING.md, "Disk
// space": 437 bytes per agent-step, 4.6 MB fixed, plus the WAL); the constants keep a margin for
// the rows of groups, which were not measured.
inline constexpr std::uint64_t kBytesPerAgentStep = 1024;
inline constexpr std::uint64_t kFixedRunBytes = 12ull << 20;
std::uint64_t estimated_run_bytes(int agents, std::uint64_t steps);

// Bytes an unprivileged writer may still use on the filesystem of `dir` (statvfs: f_bavail x
// f_frsize); nullopt when statvfs fails.
using FreeSpace = std::function<std::optional<std::uint64_t>(const std::string& dir)>;
std::optional<std::uint64_t> statvfs_free_bytes(const std::string& dir);

// Creates `run_dir`, proves it writable (a probe file written, flushed and removed) and checks
// that it has `need_bytes` free. Throws scenario::ScenarioError("swarm run", 0, "--out", why):
// nothing has started yet, so the run exits 2.
void prepare_out_dir(const std::string& run_dir, std::uint64_t need_bytes,
                     const FreeSpace& free_space = statvfs_free_bytes);

}  // namespace swarm::launcher
