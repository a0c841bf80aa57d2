# swarm_wire: the ingress checks of every topic (pure: no DDS, no logging, no clock reads).
# swarm_dds applies them to every sample it takes (docs/SECURITY.md, "Plain mode: the validated wire").
add_library(swarm_wire STATIC src/ingress.cpp)
target_include_directories(swarm_wire PUBLIC include)
target_link_libraries(swarm_wire PUBLIC swarm_messages)
