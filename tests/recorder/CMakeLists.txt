swarm_add_test(recorder_database_test SOURCES run_database_test.cpp integrity_test.cpp LIBS swarm_recorder SQLite::SQLite3)
swarm_add_test(recorder_process_test SOURCES recorder_process_test.cpp
  LIBS swarm_recorder swarm_runtime swarm_dds SQLite::SQLite3 nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 120)
add_dependencies(recorder_process_test swarm-recorder)
