# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: source_id (swarm's topics are keyed; a .msg cannot say so)
uint32 source_id
uint64 seq
uint64 step
float64 time_s
string component  # member `component` (escaped keyword): "agent", "field_service", "launcher", "coordinator", ...
string kind  # "fault_injected", "process_exit", "converged", ...
int32 severity  # 0 info, 1 warning, 2 error
string detail
