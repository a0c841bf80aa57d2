# swarm's message types as a ROS 2 interface package (colcon build --packages-select swarm_msgs).
# The msg files are generated from idl/swarm.idl (idl/ros2_idl.py; target swarm_msgs_update of
# swarm's own build) and checked against it by swarm's test ros2_swarm_msgs_match_idl.
cmake_minimum_required(VERSION 3.8)
project(swarm_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Vec3.msg"
  "msg/Pose.msg"
  "msg/Reading.msg"
  "msg/Measurement.msg"
  "msg/Clock.msg"
  "msg/GroupMessage.msg"
  "msg/GroupState.msg"
  "msg/FormationTarget.msg"
  "msg/GroupEstimate.msg"
  "msg/SwitchRequest.msg"
  "msg/Event.msg"
  "msg/TargetState.msg"
  "msg/TopicCount.msg"
  "msg/PublisherReport.msg"
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
