swarm_add_test(launcher_tests SOURCES supervisor_test.cpp preflight_test.cpp verdict_test.cpp launch_plan_test.cpp
  summary_test.cpp LIBS swarm_launcher swarm_scenario swarm_dds swarm_field swarm_mission)
# (launch_plan_test and summary_test test the launcher's own headers)
target_include_directories(launcher_tests PRIVATE ${PROJECT_SOURCE_DIR}/launcher/src)
