# swarm_faults: fault plans (a scenario's `faults:` list, `swarm fault` commands), their
# validation, the deterministic schedule of what fires at step k / time t, and the transport
# rules (drop, delay, partition) a process applies to its own DDS samples. Pure: no DDS, no
# logging, no clock reads (docs/FAULTS.md).
add_library(swarm_faults STATIC src/fault.cpp src/schedule.cpp src/transport.cpp)
target_include_directories(swarm_faults PUBLIC include)
target_link_libraries(swarm_faults PUBLIC swarm_messages nlohmann_json::nlohmann_json)
