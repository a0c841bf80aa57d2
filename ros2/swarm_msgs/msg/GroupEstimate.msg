# Generated from idl/swarm.idl by idl/ros2_idl.py: do not edit (the test
# ros2_swarm_msgs_match_idl fails when this file differs from the IDL).
# DDS key: group_id (swarm's topics are keyed; a .msg cannot say so)
uint64 group_id
uint64 step
uint32 estimator_id
uint32 epoch
Vec3 center
float64 value  # filtered field value at the centre
Vec3 gradient  # filtered gradient at the centre
float64[<=16] state  # full filter state s_k
float64[<=256] covariance  # P_k, row-major, dim(state)^2
float64[<=9] hessian  # Hessian estimate used by the model (row-major 2x2 or 3x3)
FormationTarget[<=100000] targets  # where each member should be next step
float64 snr  # average SNR, eq. (99)-(100)
string filter  # "kalman" or "hinf"
bool dissolve  # the SNR back-switch fired at `step` (Alg. 6.2.1): members go individual
