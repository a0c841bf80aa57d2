# The thesis's reference table (swarm_thesis) and `swarm reproduce`'s selection and texts: fast.
swarm_add_test(reproduce_tests
  SOURCES reference_test.cpp
  LIBS swarm_reproduce swarm_thesis swarm_scenario)
# `swarm reproduce` as a user runs it: one section with few seeds, its REPORT.md table, and its
# index.html rendered by headless Chromium with every picture loaded. About 15 s.
swarm_add_test(reproduce_report_tests
  SOURCES report_test.cpp
  LIBS swarm_thesis nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300)
target_include_directories(reproduce_report_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../integration)
add_dependencies(reproduce_report_tests swarm swarm-agent swarm-field-service swarm-recorder)
