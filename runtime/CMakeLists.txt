# swarm_runtime: what every process shell shares: spdlog setup (a named logger per component,
# a file in the run folder, warnings to the terminal), signal handling, clocks, the standard
# process flags (--dds-config, --log-level, --run-dir), and the end-of-process report.
add_library(swarm_runtime STATIC src/logging.cpp src/signals.cpp src/clock.cpp src/process.cpp src/faults.cpp src/ingress.cpp)
target_include_directories(swarm_runtime PUBLIC include)
target_link_libraries(swarm_runtime
  PUBLIC spdlog::spdlog Threads::Threads CLI11::CLI11 swarm_dds swarm_config
  nlohmann_json::nlohmann_json)
target_compile_definitions(swarm_runtime PRIVATE SWARM_SOURCE_DIR="${SWARM_SOURCE_DIR}")
