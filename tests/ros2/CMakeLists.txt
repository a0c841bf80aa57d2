# ROS 2 naming (swarm run --ros2; docs/INTEROP.md, "ROS 2"), tested with no ROS 2 installed: a plain
# Cyclone DDS reader that uses ROS 2's type names and the standard messages' IDL reads a run.

# The colcon package's msg files are those idl/swarm.idl generates, and its CMakeLists.txt lists each.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME ros2_swarm_msgs_match_idl
         COMMAND Python3::Interpreter "${SWARM_SOURCE_DIR}/idl/ros2_idl.py" "${SWARM_SOURCE_DIR}/idl/swarm.idl"
                 --check "${SWARM_SOURCE_DIR}/ros2/swarm_msgs")
set_tests_properties(ros2_swarm_msgs_match_idl PROPERTIES LABELS unit TIMEOUT 30)

swarm_add_test(ros2_unit_tests
  SOURCES ros2_names_test.cpp
  LIBS swarm_dds swarm_idl swarm_scenario swarm_launcher swarm_runtime)

swarm_add_test(ros2_run_tests
  SOURCES ros2_run_test.cpp
  LIBS swarm_dds swarm_idl swarm_runtime swarm_recorder nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 180)
add_dependencies(ros2_run_tests swarm swarm-agent swarm-field-service swarm-coordinator swarm-recorder)
