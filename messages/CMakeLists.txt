# swarm_messages: the C++ form of every topic in idl/swarm.idl. Pure logic (agent, coordinator,
# field service) speaks these; swarm_dds converts them to and from the generated C types, and
# swarm_sim carries them in memory.
add_library(swarm_messages INTERFACE)
add_library(swarm::messages ALIAS swarm_messages)
target_include_directories(swarm_messages INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(swarm_messages INTERFACE swarm_core)
