# swarm_isolation: container-per-agent without containers. One network namespace per process,
# joined by a bridge in a "switch" namespace of its own (the host's network is never touched), a
# generated Cyclone DDS config per namespace, nft partitions and drops inside namespaces, and a
# state file per run so that a crashed launcher's leftovers are found and removed. Also the
# compose-file generator for users with Docker (the same per-process Cyclone config, with peers
# by service name), and `swarm run --isolation container`: podman containers on an internal podman
# network made for the run (container.cpp), with the same generated configs and nft faults.
add_library(swarm_isolation STATIC src/command.cpp src/netns.cpp src/cyclone_config.cpp src/compose.cpp src/container.cpp)
target_include_directories(swarm_isolation PUBLIC include)
target_link_libraries(swarm_isolation PRIVATE nlohmann_json::nlohmann_json swarm_spawn tinyxml2::tinyxml2)
