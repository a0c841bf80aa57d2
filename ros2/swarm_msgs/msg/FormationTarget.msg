# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
uint32 agent_id
Vec3 position
