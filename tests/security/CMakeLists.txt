# Secure mode (docs/SECURITY.md): the credentials (unit), and real secure runs with probes that try
# to join without credentials or to forge another agent's samples (integration, a few seconds each).
swarm_add_test(security_tests SOURCES credentials_test.cpp partitions_test.cpp LIBS swarm_security swarm_dds swarm_scenario)

add_executable(secure_probe secure_probe.cpp)
target_link_libraries(secure_probe PRIVATE swarm_dds nlohmann_json::nlohmann_json)
set_target_properties(secure_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${SWARM_BIN_DIR}")

swarm_add_test(secure_run_tests SOURCES secure_run_test.cpp
  LIBS swarm_runtime swarm_recorder nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300)
add_dependencies(secure_run_tests swarm swarm-agent swarm-field-service swarm-recorder secure_probe)
