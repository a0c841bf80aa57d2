# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: target_id (swarm's topics are keyed; a .msg cannot say so)
uint32 target_id
uint64 step
Vec3 position
Vec3 velocity
