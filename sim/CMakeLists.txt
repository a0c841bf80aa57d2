# swarm_sim: a whole swarm in one process. The same AgentLogic and World as the processes, driven
# by an in-memory bus with the lock-step semantics of the DDS run (same seed, same trajectories),
# for tests and Monte Carlo sweeps.
add_library(swarm_sim STATIC src/simulation.cpp)
target_include_directories(swarm_sim PUBLIC include)
target_link_libraries(swarm_sim PUBLIC swarm_agent swarm_field swarm_mission swarm_scenario swarm_groups)
