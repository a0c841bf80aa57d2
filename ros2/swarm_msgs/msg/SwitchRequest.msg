# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: agent_id (swarm's topics are keyed; a .msg cannot say so)
# Mode (an IDL enum in swarm.idl)
uint32 MODE_STARTING=0
uint32 MODE_INDIVIDUAL=1
uint32 MODE_COOPERATIVE=2
uint32 MODE_GRADIENT_FREE=3
uint32 MODE_TRACKING=4
uint32 MODE_LEVEL_SURFACE=5
uint32 MODE_STOPPED=6
uint32 MODE_REQUESTING=7

uint32 agent_id
uint64 step
uint32 from_mode
uint32 to_mode
uint32 n_min
Vec3 position
string reason
