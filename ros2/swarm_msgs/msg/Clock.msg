# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: world_id (swarm's topics are keyed; a .msg cannot say so)
uint32 world_id
uint64 step  # the step agents act in now
float64 time_s  # world time = step * dt in lock-step, wall time otherwise
float64 dt  # seconds per step
uint32 live_agents
bool lockstep
bool stop  # mission over: agents finish and exit
string reason  # why it stopped ("converged", "max_steps", "interrupted", ...)
