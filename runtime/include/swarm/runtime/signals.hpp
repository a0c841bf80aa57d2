#pragma once
#include <atomic>
#include <functional>

namespace swarm::runtime {

// Installs SIGINT/SIGTERM/SIGHUP handlers that set a flag (and run `on_signal` from a helper
// thread, e.g. to interrupt a DDS wait set). SIGPIPE is ignored.
void install_stop_handlers(std::function<void(int)> on_signal = {});
bool stop_requested();
int stop_signal();  // the signal that asked us to stop, 0 if none
void request_stop(int sig = 0);

}  // namespace swarm::runtime
