# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: agent_id (swarm's topics are keyed; a .msg cannot say so)
uint32 agent_id
uint32 incarnation  # the Pose's incarnation
uint64 step  # step at which it was taken (the Pose's step)
uint64 deliver_step  # lock-step: the step during which it is delivered (step + whole-step
Vec3 position  # where it was taken
float64 value  # noisy field value y = z + w
float64[<=16] bearings  # noisy bearings to targets (Sec. 6.4, eq. (103)); empty otherwise
float64 taken_time_s  # field-service clock when the pose was published (at most latency_ms before it was read)
float64 delivered_time_s  # field-service clock when the reading was sent
float64 latency_ms  # the injected wall-clock latency
bool dropped  # lock-step only: the reading was lost (value is meaningless)
