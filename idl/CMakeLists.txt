# swarm_idl: the C types and descriptors that Cyclone's idlc generates, compiled once into a static
# library. (idlc_generate makes an INTERFACE target whose .c files would be compiled again by every
# target that links it, so we take its sources and compile them here.)
# - swarm.idl: swarm's topics;
# - swarm_ros2.idl: the same types in ROS 2's layout (swarm_msgs::msg::dds_::Pose_, ...), generated
#   from swarm.idl by ros2_idl.py with swarm_ros2_layout.hpp, the static_asserts that both C forms
#   are binary-identical (swarm run --ros2; docs/INTEROP.md, "ROS 2");
# - ros2_std.idl: the ROS 2 standard messages swarm mirrors into with --ros2.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(SWARM_ROS2_IDL "${CMAKE_CURRENT_BINARY_DIR}/ros2/swarm_ros2.idl")
set(SWARM_ROS2_LAYOUT "${CMAKE_CURRENT_BINARY_DIR}/swarm_ros2_layout.hpp")
add_custom_command(
  OUTPUT "${SWARM_ROS2_IDL}" "${SWARM_ROS2_LAYOUT}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/ros2"
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/ros2_idl.py" "${CMAKE_CURRENT_SOURCE_DIR}/swarm.idl"
          --idl "${SWARM_ROS2_IDL}" --layout "${SWARM_ROS2_LAYOUT}"
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/ros2_idl.py" "${CMAKE_CURRENT_SOURCE_DIR}/swarm.idl"
  COMMENT "ROS 2 layout of idl/swarm.idl"
  VERBATIM)
add_custom_target(swarm_ros2_idl_files DEPENDS "${SWARM_ROS2_IDL}" "${SWARM_ROS2_LAYOUT}")

idlc_generate(TARGET swarm_idl_gen FILES swarm.idl ros2_std.idl "${SWARM_ROS2_IDL}" WARNINGS no-implicit-extensibility)
add_dependencies(swarm_idl_gen_generate swarm_ros2_idl_files)
get_target_property(_swarm_idl_sources swarm_idl_gen INTERFACE_SOURCES)
add_library(swarm_idl STATIC ${_swarm_idl_sources})
add_dependencies(swarm_idl swarm_idl_gen_generate)
target_include_directories(swarm_idl PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(swarm_idl PUBLIC CycloneDDS::ddsc)
set_target_properties(swarm_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Per source, so that it comes after the target's -Wpedantic (swarm_warnings, cmake/SwarmBuildFlags.cmake).
set_source_files_properties(${_swarm_idl_sources} PROPERTIES COMPILE_OPTIONS -Wno-pedantic)

# ros2/swarm_msgs/msg/*.msg (the colcon package) are generated from swarm.idl too, and kept in the
# source tree so that the package builds without swarm: `cmake --build --preset release --target
# swarm_msgs_update` rewrites them; the test ros2_swarm_msgs_match_idl fails when they differ.
set(SWARM_MSGS_DIR "${SWARM_SOURCE_DIR}/ros2/swarm_msgs/msg")
add_custom_target(swarm_msgs_update
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/ros2_idl.py" "${CMAKE_CURRENT_SOURCE_DIR}/swarm.idl"
          --msg "${SWARM_MSGS_DIR}"
  COMMENT "ros2/swarm_msgs/msg from idl/swarm.idl"
  VERBATIM)
