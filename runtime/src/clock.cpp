#include "swarm/runtime/clock.hpp"

#include <unistd.h>

#include <fstream>
#include <thread>

#include "swarm/runtime/faults.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::runtime {

double wall_seconds() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count() + clock_offset_s();  // + a skew fault
}

void sleep_until(SteadyClock::time_point t) {
  using namespace std::chrono;
  while (!stop_requested()) {
    const auto now = SteadyClock::now();
    if (now >= t) return;
    std::this_thread::sleep_for(std::min<SteadyClock::duration>(t - now, milliseconds(50)));
  }
}

double rss_mb() {
  std::ifstream f("/proc/self/statm");
  long pages_total = 0, pages_rss = 0;
  f >> pages_total >> pages_rss;
  return static_cast<double>(pages_rss) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace swarm::runtime
