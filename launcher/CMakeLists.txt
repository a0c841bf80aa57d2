# swarm_launcher: `swarm run` as a library: process supervision, the run folder, live progress
# (a DDS observer of poses, clock and events), the summary.
add_library(swarm_launcher STATIC src/supervisor.cpp src/run.cpp src/plan.cpp src/environment.cpp src/supervision.cpp
  src/summary.cpp src/progress.cpp src/observer.cpp src/injector.cpp src/preflight.cpp src/verdict.cpp)
target_include_directories(swarm_launcher PUBLIC include)
target_link_libraries(swarm_launcher
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE swarm_core swarm_spawn swarm_faults swarm_isolation swarm_runtime swarm_dds swarm_security swarm_mission swarm_scenario swarm_field swarm_report swarm_agent)
