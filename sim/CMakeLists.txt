# swarm_sim: a whole swarm in one process. The processes' drivers (swarm_driver) wired to an
# in-memory bus instead of DDS (same seed, same trajectories), for tests and Monte Carlo sweeps.
add_library(swarm_sim STATIC src/simulation.cpp)
target_include_directories(swarm_sim PUBLIC include)
target_link_libraries(swarm_sim PUBLIC swarm_agent swarm_field swarm_mission swarm_config swarm_groups PRIVATE swarm_driver)
