# swarm_analyze: the `swarm analyze` subcommands (explorability, nmin, hinf, kalman) over swarm_core.
add_library(swarm_analyze STATIC src/analyze.cpp)
target_include_directories(swarm_analyze PUBLIC include)
target_link_libraries(swarm_analyze PUBLIC CLI11::CLI11 PRIVATE swarm_core nlohmann_json::nlohmann_json)
