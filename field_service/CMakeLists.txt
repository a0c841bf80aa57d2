# swarm_field: the pure world model (fields, noise, latency, moving targets, World::answer). No DDS, no logging,
# no clock reads; the field service process is a shell around it.
add_library(swarm_field STATIC src/field.cpp src/noise.cpp src/latency.cpp src/world.cpp src/target.cpp)
target_include_directories(swarm_field PUBLIC include)
target_link_libraries(swarm_field PUBLIC swarm_core swarm_messages)

# swarm_field_shell: FieldShell, the world over DDS (its driver, its endpoints, its timing).
add_library(swarm_field_shell STATIC shell/field_shell.cpp shell/startup_gates.cpp)
target_include_directories(swarm_field_shell PUBLIC shell/include)
target_link_libraries(swarm_field_shell PUBLIC swarm_config spdlog::spdlog PRIVATE swarm_driver swarm_dds swarm_runtime nlohmann_json::nlohmann_json)

add_executable(swarm-field-service main.cpp)
target_link_libraries(swarm-field-service PRIVATE swarm_field_shell swarm_runtime swarm_scenario)
