<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypenamespace="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>swarm_msgs</name>
  <version>0.1.0</version>
  <description>
    The message types of swarm's DDS topics (idl/swarm.idl), for ROS 2 nodes and tools that read or
    join a `swarm run --ros2` run: Pose on /swarm/pose, Reading on /swarm/reading, and so on
    (docs/INTEROP.md, "ROS 2"). The msg files are generated from idl/swarm.idl.
  </description>
  <maintainer email="swarm@example.org">swarm</maintainer>
  <license>MIT</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
