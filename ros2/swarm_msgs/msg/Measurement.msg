# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: agent_id (swarm's topics are keyed; a .msg cannot say so)
uint32 agent_id
uint64 step
Vec3 position
float64 value
float64 noise_variance  # the agent's current estimate of its noise variance (eq. (46) or detrended)
uint64 group_id
float64[<=16] bearings
bool missing  # cooperative step: this member's reading of `step` did not arrive (lost or late)
