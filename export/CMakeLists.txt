# swarm_export: a recorded run to standard formats (`swarm export`): MCAP (a writer of the public
# specification, no library) and CSV. Reads the run database only; pure of DDS.
add_library(swarm_export STATIC src/mcap_writer.cpp src/csv.cpp src/run_export.cpp)
target_include_directories(swarm_export PUBLIC include)
target_link_libraries(swarm_export PUBLIC nlohmann_json::nlohmann_json PRIVATE swarm_recorder SQLite::SQLite3)
