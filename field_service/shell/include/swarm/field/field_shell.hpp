#pragma once
// FieldShell: the world of a run over DDS. It owns the field service's DDS endpoints and is the
// WorldPort of the world's pure driver (swarm_driver's WorldDriver, the same driver the in-memory
// simulation runs). Everything about time and the wire lives here: waiting for the agents at
// start-up and for the recorder's start-up gate, holding delayed replies until they are due, the
// clock's heartbeat, the wall-clock timer, and the process's report. swarm-field-service's main
// only parses flags and runs it.
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "swarm/config/scenario.hpp"

namespace swarm::field {

struct FieldShellOptions {
  double start_timeout_s = 60.0;  // wait this long for every agent's first pose
  std::string run_dir = ".";
  double recorder_wait_s = 0.0;  // the recorder's start-up gate (0: no recorder)
};

class FieldShell {
 public:
  FieldShell(scenario::Scenario sc, const FieldShellOptions& o, std::shared_ptr<spdlog::logger> log);
  ~FieldShell();
  FieldShell(const FieldShell&) = delete;
  FieldShell& operator=(const FieldShell&) = delete;
  // Runs the world until the referee stops it, every agent is lost, or a stop is requested;
  // returns the process's exit code (runtime::ExitCode).
  int run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::field
