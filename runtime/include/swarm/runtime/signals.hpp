#pragma once
#include <atomic>
#include <functional>

namespace swarm::runtime {

// Routes SIGINT/SIGTERM/SIGHUP to a helper thread that sets the stop flag (and runs the stop
// callback, e.g. to interrupt a DDS wait set). SIGPIPE is ignored. Call it first in main, before
// any thread exists (logging, DDS): threads started later inherit the blocked signal mask, so no
// other thread takes the default action (termination) on a signal. Idempotent.
void install_stop_handlers();
// Sets the function run (on the helper thread) when a stop signal arrives. Returns once a running
// call of the previous function has ended; the previous function is not called again. The
// function must not call set_stop_callback itself.
void set_stop_callback(std::function<void(int)> on_signal);
bool stop_requested();
int stop_signal();  // the signal that asked us to stop, 0 if none
void request_stop(int sig = 0);

}  // namespace swarm::runtime
