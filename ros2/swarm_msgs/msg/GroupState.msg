# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: group_id (swarm's topics are keyed; a .msg cannot say so)
uint64 group_id
uint32 epoch
uint32[<=100000] members
uint32 estimator_id  # the member computing the group estimate
uint32 n_min
uint64 formed_step
uint64 step
bool dissolved
string change  # "formed", "member_lost", "recruited", "below_min", "merged", "dissolved"
string reason
