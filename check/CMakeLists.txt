# swarm_check: invariants over a recorded run (`swarm check`, and `swarm run` at its end).
add_library(swarm_check STATIC src/check.cpp)
target_include_directories(swarm_check PUBLIC include)
target_link_libraries(swarm_check PUBLIC nlohmann_json::nlohmann_json swarm_recorder PRIVATE SQLite::SQLite3)
