# Reliability: the shipped fault scenarios and live `swarm fault` commands over real DDS (label
# fault, run by .ci/run through `ctest -L 'soak|fault'`). Each test runs one swarm of 5 agents.
swarm_add_test(reliability_tests
  SOURCES fault_runs_test.cpp
  LIBS swarm_recorder nlohmann_json::nlohmann_json
  LABELS fault
  TIMEOUT 300)
add_dependencies(reliability_tests swarm swarm-agent swarm-field-service swarm-recorder)
