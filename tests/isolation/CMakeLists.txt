# isolation: generated Cyclone configs, the compose file, the Dockerfile (unit, no root), and
# network namespaces for real (label fault: needs root, creates namespaces, runs swarms).
swarm_add_test(isolation_tests
  SOURCES config_test.cpp compose_test.cpp dockerfile_test.cpp
  LIBS swarm_isolation yaml-cpp)
swarm_add_test(isolation_netns_tests
  SOURCES netns_test.cpp run_netns_test.cpp
  LIBS swarm_isolation swarm_sim swarm_scenario nlohmann_json::nlohmann_json
  LABELS fault
  TIMEOUT 300)
add_dependencies(isolation_netns_tests swarm swarm-agent swarm-field-service swarm-recorder)
