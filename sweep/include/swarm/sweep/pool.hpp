#pragma once
// The one worker pool of sweeps and reproduce: every index of [0, n) is taken once, by whichever
// of `jobs` threads is free, until all are done or stop() says to take no more (the running ones
// finish). on_done(i, finished) is called after each task, on that task's thread.
#include <cstddef>
#include <functional>

namespace swarm::sweep {

void for_each_index(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& task,
                    const std::function<bool()>& stop,
                    const std::function<void(std::size_t index, std::size_t finished)>& on_done = {});

// The number of threads for `requested` jobs: one per core for 0, and never fewer than one.
unsigned jobs_for(unsigned requested);

}  // namespace swarm::sweep
