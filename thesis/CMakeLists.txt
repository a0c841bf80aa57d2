# swarm_thesis: the thesis's reference results and the tolerances swarm is held to (pure data;
# `swarm reproduce` and the strategy, tracking and surface tests read it).
add_library(swarm_thesis STATIC src/reference.cpp)
target_include_directories(swarm_thesis PUBLIC include)
