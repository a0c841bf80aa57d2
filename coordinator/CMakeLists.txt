# swarm_groups: the decentralised group-formation protocol as a pure state machine (no DDS, no
# logging, no clock): messages and time in, messages out. Protocol: docs/GROUP_FORMATION.md.
# The lead adds the `swarm-coordinator` executable (the DDS shell around it) here later.
file(GLOB SWARM_GROUPS_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(swarm_groups STATIC ${SWARM_GROUPS_SOURCES})
target_include_directories(swarm_groups PUBLIC include)
target_link_libraries(swarm_groups PUBLIC swarm_messages)
