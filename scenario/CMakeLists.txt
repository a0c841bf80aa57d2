# swarm_scenario: YAML scenario files -> validated scenario::Scenario (swarm_config; docs/SCENARIOS.md).
# One source per section of the file format (src/sections.hpp). The only code that knows YAML.
add_library(swarm_scenario STATIC
  src/scenario.cpp
  src/document.cpp
  src/world_section.cpp
  src/run_sections.cpp
  src/strategy_section.cpp
  src/faults_section.cpp
  src/files.cpp
  src/yaml_reader.cpp)
target_include_directories(swarm_scenario PUBLIC include PRIVATE src)
target_link_libraries(swarm_scenario PUBLIC swarm_config PRIVATE yaml-cpp)
