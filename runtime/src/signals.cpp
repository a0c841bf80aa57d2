#include "swarm/runtime/signals.hpp"

#include <pthread.h>
#include <signal.h>

#include <mutex>
#include <thread>

namespace swarm::runtime {
namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
std::mutex g_mutex;
std::function<void(int)> g_callback;
std::once_flag g_once;
}  // namespace

void set_stop_callback(std::function<void(int)> on_signal) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_callback = std::move(on_signal);
}

// A dedicated thread waits for the signals with sigwait, so the callback may do anything
// (not restricted to async-signal-safe calls). All other threads block these signals.
void install_stop_handlers() {
  std::call_once(g_once, [] {
    ::signal(SIGPIPE, SIG_IGN);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set]() {
      for (;;) {
        int sig = 0;
        if (sigwait(&set, &sig) != 0) continue;
        request_stop(sig);
        // Called under the lock: once set_stop_callback has replaced a callback, the old one is
        // never running and never runs again, so it may capture what its owner destroys next (a
        // pack's agents, a shell). (A copy called outside the lock could run on a pack that
        // run_pack had already destroyed.)
        std::lock_guard<std::mutex> lock(g_mutex);
        if (g_callback) g_callback(sig);
      }
    }).detach();
  });
}

bool stop_requested() { return g_stop.load(std::memory_order_relaxed); }
int stop_signal() { return g_signal.load(); }
void request_stop(int sig) {
  if (sig != 0) g_signal.store(sig);
  g_stop.store(true);
}

}  // namespace swarm::runtime
