# swarm_driver: the step drivers, pure (no DDS, no logging, no clock reads). AgentDriver runs one
# agent's steps (readings in order, the lock-step and forced-step policy, routing its outputs);
# WorldDriver the world's (barrier, replies, referee). Each is driven through a small port that
# the DDS shells (swarm_agent_shell, swarm_field_shell) and the in-memory bus (swarm_sim) implement.
add_library(swarm_driver STATIC src/agent_driver.cpp src/world_driver.cpp)
target_include_directories(swarm_driver PUBLIC include)
target_link_libraries(swarm_driver PUBLIC swarm_agent swarm_field swarm_mission PRIVATE nlohmann_json::nlohmann_json)
