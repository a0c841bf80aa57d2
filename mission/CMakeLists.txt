# swarm_mission: the referee of a run (pure): distances to the sources, the stop condition of
# the scenario, convergence. The field service decides with it when the world stops; the
# launcher and the in-memory simulation report with it.
add_library(swarm_mission STATIC src/referee.cpp)
target_include_directories(swarm_mission PUBLIC include)
target_link_libraries(swarm_mission PUBLIC swarm_config swarm_field swarm_messages)
