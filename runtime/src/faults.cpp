#include "swarm/runtime/faults.hpp"

#include <sys/stat.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "swarm/dds/fault_gate.hpp"

namespace swarm::runtime {
namespace {
std::atomic<double> g_offset{0.0};
std::once_flag g_watch_once;
}  // namespace

double clock_offset_s() { return g_offset.load(std::memory_order_relaxed); }

bool apply_fault_file(const std::string& path, std::string* error) {
  std::ifstream f(path);
  if (!f) {  // no file (yet), or removed: no faults
    dds::set_process_faults(nullptr);
    g_offset.store(0.0);
    return true;
  }
  try {
    const auto j = nlohmann::json::parse(f);
    auto pf = std::make_shared<faults::ProcessFaults>(faults::process_faults_from_json(j));
    g_offset.store(pf->clock_offset_s);
    dds::set_process_faults(std::move(pf));
    return true;
  } catch (const std::exception& e) {
    if (error) *error = path + ": " + e.what();
    return false;
  }
}

void watch_fault_file(const std::string& path) {
  std::call_once(g_watch_once, [path] {
    std::string error;
    if (!apply_fault_file(path, &error)) std::fprintf(stderr, "warning: faults: %s\n", error.c_str());
    std::thread([path] {
      struct timespec last_mtime {};
      off_t last_size = -1;
      bool existed = false;
      {
        struct stat st {};
        if (::stat(path.c_str(), &st) == 0) {
          last_mtime = st.st_mtim;
          last_size = st.st_size;
          existed = true;
        }
      }
      while (true) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        struct stat st {};
        const bool exists = ::stat(path.c_str(), &st) == 0;
        const bool changed =
            exists != existed || (exists && (st.st_mtim.tv_sec != last_mtime.tv_sec ||
                                             st.st_mtim.tv_nsec != last_mtime.tv_nsec || st.st_size != last_size));
        if (!changed) continue;
        existed = exists;
        if (exists) {
          last_mtime = st.st_mtim;
          last_size = st.st_size;
        }
        std::string err;
        if (!apply_fault_file(path, &err)) std::fprintf(stderr, "warning: faults: %s\n", err.c_str());
      }
    }).detach();
  });
}

}  // namespace swarm::runtime
