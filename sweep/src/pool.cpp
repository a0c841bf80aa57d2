#include "swarm/sweep/pool.hpp"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace swarm::sweep {

void for_each_index(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& task,
                    const std::function<bool()>& stop, const std::function<void(std::size_t, std::size_t)>& on_done) {
  std::atomic<std::size_t> next{0}, finished{0};
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || (stop && stop())) return;
      task(i);
      const std::size_t f = finished.fetch_add(1) + 1;
      if (on_done) on_done(i, f);
    }
  };
  const unsigned threads = std::max(1u, std::min<unsigned>(jobs, static_cast<unsigned>(std::max<std::size_t>(n, 1))));
  std::vector<std::thread> pool;
  for (unsigned j = 1; j < threads; ++j) pool.emplace_back(worker);
  worker();  // this thread is one of them
  for (auto& t : pool) t.join();
}

unsigned jobs_for(unsigned requested) {
  return requested ? requested : std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace swarm::sweep
