# swarm_groups: the decentralised group-formation protocol as a pure state machine (no DDS, no
# logging, no clock): messages and time in, messages out. Protocol: docs/GROUP_FORMATION.md.
add_library(swarm_groups STATIC src/group_member.cpp src/group_candidate.cpp src/group_requester.cpp
  src/group_membership.cpp src/presence.cpp src/simnet.cpp)
target_include_directories(swarm_groups PUBLIC include)
target_link_libraries(swarm_groups PUBLIC swarm_messages)

# swarm_groups_dds: GroupShell, the wiring of one GroupMember to DDS (shared by swarm-agent and
# swarm-coordinator). Kept out of swarm_groups, which stays pure.
add_library(swarm_groups_dds STATIC shell/group_shell.cpp)
target_include_directories(swarm_groups_dds PUBLIC shell/include)
target_link_libraries(swarm_groups_dds PUBLIC swarm_groups swarm_dds spdlog::spdlog nlohmann_json::nlohmann_json)

# swarm-coordinator: one GroupMember for one agent id over DDS, for agents whose own process
# cannot embed it (e.g. a robot running foreign code that publishes its Pose).
add_executable(swarm-coordinator main.cpp)
target_link_libraries(swarm-coordinator PRIVATE swarm_groups_dds swarm_groups swarm_runtime swarm_scenario swarm_field)
