# swarm_sweep: one episode of a sweep, in process or as a real `swarm run`, and its figures
# (episodes.hpp, table.hpp); the worker pool of sweeps and reproduce (pool.hpp); a whole sweep,
# its summary and its --out folder (sweep.hpp: `swarm sweep`).
add_library(swarm_sweep STATIC src/episodes.cpp src/table.cpp src/pool.cpp src/sweep.cpp)
target_include_directories(swarm_sweep PUBLIC include)
target_link_libraries(swarm_sweep PUBLIC nlohmann_json::nlohmann_json swarm_config swarm_tracking swarm_surface
  PRIVATE swarm_core swarm_sim swarm_launcher swarm_report swarm_runtime swarm_field swarm_thesis Threads::Threads)
