# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: sender (swarm's topics are keyed; a .msg cannot say so)
# GroupMsgKind (an IDL enum in swarm.idl)
uint32 GROUP_REQUEST=0
uint32 GROUP_ACCEPT=1
uint32 GROUP_REFUSE=2
uint32 GROUP_COMMIT=3
uint32 GROUP_ABORT=4
uint32 GROUP_LEAVE=5
uint32 GROUP_HEARTBEAT=6
uint32 GROUP_DISSOLVE=7
uint32 GROUP_MERGE=8

uint32 sender
uint64 seq  # per sender, for duplicate detection
uint32 kind
uint64 request_id  # (requester << 32) | requester's counter
uint64 group_id
uint32 epoch  # membership epoch of the group
uint32[<=100000] recipients  # empty = every agent
uint32[<=100000] members
uint32 n_min
uint64 step
float64 time_s
string reason
