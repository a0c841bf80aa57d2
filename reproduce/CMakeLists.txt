# swarm_reproduce: every thesis experiment (swarm_thesis) as a sweep and a real run (swarm_sweep),
# put beside the thesis's figures in REPORT.md and index.html (`swarm reproduce`).
add_library(swarm_reproduce STATIC src/reproduce.cpp src/render.cpp)
target_include_directories(swarm_reproduce PUBLIC include)
target_link_libraries(swarm_reproduce PUBLIC swarm_thesis nlohmann_json::nlohmann_json
  PRIVATE swarm_core swarm_sweep swarm_scenario swarm_runtime Threads::Threads)
