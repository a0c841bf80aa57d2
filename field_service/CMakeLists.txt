# swarm_field: the pure world model (fields, noise, latency, moving targets, World::answer). No DDS, no logging,
# no clock reads; the field service process is a shell around it.
add_library(swarm_field STATIC src/field.cpp src/noise.cpp src/latency.cpp src/world.cpp src/target.cpp)
target_include_directories(swarm_field PUBLIC include)
target_link_libraries(swarm_field PUBLIC swarm_core swarm_messages)



add_executable(swarm-field-service main.cpp)
target_link_libraries(swarm-field-service PRIVATE swarm_field swarm_mission swarm_runtime)
