#pragma once
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace swarm::runtime {

struct LogOptions {
  std::string component;       // logger name, e.g. "agent-3", "field", "launcher"
  std::string file;            // log file (empty: none)
  std::string level = "info";  // trace, debug, info, warn, error, off
  bool console = true;         // warnings and errors to stderr
};

// Creates the named logger (file sink at `level`, stderr sink at warn), registers it as the
// default logger and returns it. Throws std::invalid_argument on an unknown level.
std::shared_ptr<spdlog::logger> setup_logging(const LogOptions& opts);

// Parses a level name; throws std::invalid_argument naming the valid ones.
spdlog::level::level_enum parse_level(const std::string& level);

}  // namespace swarm::runtime
