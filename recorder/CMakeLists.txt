# swarm_recorder: the run database (schema + batched writer RunDatabase), pure of DDS.
# swarm-recorder: the process that records every topic into RUN_DIR/run.db.
# swarm-recorder-bench: sustained rows/s of RunDatabase for a 128-agent, 50 Hz swarm.
add_library(swarm_recorder STATIC src/schema.cpp src/run_database.cpp src/completeness.cpp src/query.cpp src/integrity.cpp)
target_include_directories(swarm_recorder PUBLIC include)
target_link_libraries(swarm_recorder PUBLIC swarm_messages nlohmann_json::nlohmann_json PRIVATE SQLite::SQLite3)

add_executable(swarm-recorder main.cpp)
target_link_libraries(swarm-recorder PRIVATE swarm_recorder swarm_runtime swarm_scenario yaml-cpp)
target_compile_definitions(swarm-recorder PRIVATE SWARM_VERSION="${PROJECT_VERSION}")

add_executable(swarm-recorder-bench bench.cpp)
target_link_libraries(swarm-recorder-bench PRIVATE swarm_recorder CLI11::CLI11)
