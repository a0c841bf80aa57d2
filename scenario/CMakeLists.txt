# swarm_scenario: YAML scenario files -> validated Scenario (docs/SCENARIOS.md).
add_library(swarm_scenario STATIC src/scenario.cpp src/yaml_reader.cpp src/faults_section.cpp)
target_include_directories(swarm_scenario PUBLIC include PRIVATE src)
target_link_libraries(swarm_scenario PUBLIC swarm_field swarm_faults PRIVATE yaml-cpp)
