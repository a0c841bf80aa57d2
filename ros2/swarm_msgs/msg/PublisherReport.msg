# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: process (swarm's topics are keyed; a .msg cannot say so)
string process
uint32 pid
TopicCount[<=32] counts
