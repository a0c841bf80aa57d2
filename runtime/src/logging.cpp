#include "swarm/runtime/logging.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <stdexcept>
#include <vector>

namespace swarm::runtime {

spdlog::level::level_enum parse_level(const std::string& level) {
  static const char* names[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  for (int i = 0; i < 7; ++i)
    if (level == names[i]) return static_cast<spdlog::level::level_enum>(i);
  throw std::invalid_argument("unknown log level '" + level +
                              "' (expected trace, debug, info, warn, error, critical or off)");
}

std::shared_ptr<spdlog::logger> setup_logging(const LogOptions& opts) {
  const auto level = parse_level(opts.level);
  std::vector<spdlog::sink_ptr> sinks;
  if (!opts.file.empty()) {
    auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(opts.file, false);
    file->set_level(level);
    file->set_pattern("%Y-%m-%dT%H:%M:%S.%f %^%-5l%$ [%n] %v");
    sinks.push_back(file);
  }
  if (opts.console) {
    auto err = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    err->set_level(opts.file.empty() ? level : std::max(level, spdlog::level::warn));
    err->set_pattern("%^%l%$ [%n] %v");
    sinks.push_back(err);
  }
  auto logger = std::make_shared<spdlog::logger>(opts.component, sinks.begin(), sinks.end());
  logger->set_level(level);
  logger->flush_on(spdlog::level::warn);
  spdlog::drop(opts.component);
  spdlog::register_logger(logger);
  spdlog::set_default_logger(logger);
  spdlog::flush_every(std::chrono::seconds(1));
  return logger;
}

}  // namespace swarm::runtime
