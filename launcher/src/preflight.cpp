#include "swarm/launcher/preflight.hpp"

#include <sys/statvfs.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "swarm/scenario/scenario.hpp"

namespace swarm::launcher {
namespace fs = std::filesystem;

namespace {

std::string mib(std::uint64_t bytes) {
  char b[48];
  std::snprintf(b, sizeof b, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return b;
}

[[noreturn]] void throw_refusal(const std::string& why) { throw scenario::ScenarioError("swarm run", 0, "--out", why); }

}  // namespace

std::uint64_t estimated_run_bytes(int agents, std::uint64_t steps) {
  const auto a = static_cast<std::uint64_t>(agents < 1 ? 1 : agents);
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  if (steps > (max - kFixedRunBytes) / a / kBytesPerAgentStep) return max;
  return kFixedRunBytes + a * steps * kBytesPerAgentStep;
}

std::optional<std::uint64_t> statvfs_free_bytes(const std::string& dir) {
  struct statvfs v {};
  if (::statvfs(dir.c_str(), &v) != 0) return std::nullopt;
  return static_cast<std::uint64_t>(v.f_bavail) * static_cast<std::uint64_t>(v.f_frsize);
}

void prepare_out_dir(const std::string& run_dir, std::uint64_t need_bytes, const FreeSpace& free_space) {
  std::error_code ec;
  const bool existed = fs::exists(run_dir, ec);
  // A refused run leaves no folder behind that it made itself.
  const auto refuse = [&](const std::string& why) {
    std::error_code e;
    if (!existed) fs::remove(run_dir, e);
    throw_refusal(why);
  };
  fs::create_directories(run_dir, ec);
  if (ec) refuse(run_dir + " cannot be created: " + ec.message());
  if (!fs::is_directory(run_dir, ec)) refuse(run_dir + " is not a folder");
  // A probe of one SQLite page: a folder that takes a file name but no data (a full disk, a
  // read-only mount, no permission) fails here, not in the recorder mid-run.
  const fs::path probe = fs::path(run_dir) / ".swarm-write-probe";
  {
    std::FILE* f = std::fopen(probe.c_str(), "wb");
    if (!f) refuse(run_dir + " is not writable: " + std::string(std::strerror(errno)));
    const std::vector<char> page(4096, 0);
    const bool wrote = std::fwrite(page.data(), 1, page.size(), f) == page.size() && std::fflush(f) == 0;
    const int err = errno;
    const bool closed = std::fclose(f) == 0;
    fs::remove(probe, ec);
    if (!wrote || !closed) refuse(run_dir + " is not writable: " + std::string(std::strerror(err)));
  }
  const std::optional<std::uint64_t> free = free_space(run_dir);
  if (!free) refuse(run_dir + ": cannot tell the free space (statvfs failed)");
  if (*free < need_bytes)
    refuse(run_dir + " has " + mib(*free) + " free, the run needs about " + mib(need_bytes) +
           " (agents x max_steps x " + std::to_string(kBytesPerAgentStep) + " bytes + " + mib(kFixedRunBytes) +
           "): free space, choose another --out, or lower stop.max_steps");
}

}  // namespace swarm::launcher
