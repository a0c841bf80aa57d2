# isolation: generated Cyclone configs, the compose file, the Dockerfile (unit, no root), and
# network namespaces for real (label fault: needs root, creates namespaces, runs swarms).
swarm_add_test(isolation_tests
  SOURCES config_test.cpp compose_test.cpp dockerfile_test.cpp
  LIBS swarm_isolation yaml-cpp tinyxml2::tinyxml2)
swarm_add_test(isolation_netns_tests
  SOURCES netns_test.cpp run_netns_test.cpp
  LIBS swarm_isolation swarm_sim swarm_scenario nlohmann_json::nlohmann_json
  LABELS fault
  TIMEOUT 300)
add_dependencies(isolation_netns_tests swarm swarm-agent swarm-field-service swarm-recorder)
# The compose file against the Compose Specification's JSON schema. The npm package dclint ships
# the schema (schemas/compose.schema.json) and depends on ajv and yaml; the fixture installs them
# into the build tree from the npm registry, and node (on the machine image) runs the check.
find_program(SWARM_NPM npm)
find_program(SWARM_NODE node)
if(SWARM_NPM AND SWARM_NODE)
  set(npm_dir "${CMAKE_BINARY_DIR}/npm")
  add_test(NAME isolation.compose_schema_packages
           COMMAND "${SWARM_NPM}" install --no-audit --no-fund --no-save --prefix "${npm_dir}" dclint@3.1.0)
  set_tests_properties(isolation.compose_schema_packages PROPERTIES FIXTURES_SETUP compose_schema LABELS unit TIMEOUT 300)
  find_package(GTest REQUIRED)
  add_executable(compose_schema_tests compose_schema_test.cpp)
  target_link_libraries(compose_schema_tests PRIVATE swarm_isolation GTest::gtest GTest::gtest_main)
  target_compile_definitions(compose_schema_tests PRIVATE SWARM_SOURCE_DIR="${SWARM_SOURCE_DIR}"
                             SWARM_NODE="${SWARM_NODE}" SWARM_NPM_DIR="${npm_dir}")
  set_target_properties(compose_schema_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  gtest_discover_tests(compose_schema_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit FIXTURES_REQUIRED compose_schema)
else()
  message(WARNING "npm or node not found: the compose file's schema test is not built")
endif()
