# thesis-6.4.5-pair: bearings-only tracking by one two-agent group (Sec. 6.4.5, Fig. 30).
#
# T = 0.1 s, sigma_w = 0.4 rad, sigma_v = 0.2, target speed 0.1 (constant velocity); the group's
# centre moves towards the EKF's target estimate at the target's speed (eq. (119)); the two agents
# keep the perpendicular two-agent form (Sec. 6.4.5: the two bearing lines perpendicular, since
# a pair on a line through the target cannot observe it). The thesis gives no start positions:
# ours put the target about 5 away.
# Thesis outcome (Fig. 30): the group closes in, the formation shrinks as it does, the estimates
# (green dots) scatter more than with four agents (Fig. 31).
# Measured by tests/tracking (TrackingScenarios.*): see docs/SCENARIOS.md, "track_bearing".
# Measured over 20 seeds, in process (swarm sweep thesis-6.4.5-pair --seeds 20) / over processes
# (the same with --mode dds): final group-target distance median 4.14 / 4.12, estimate error
# (mean over the second half) median 0.50 / 0.58.
name: thesis-6.4.5-pair
description: Thesis Sec. 6.4.5 (Fig. 30), one pair tracks a target at speed 0.1, sigma_w = 0.4
seed: 1

field: {kind: bowl}  # not read by track_bearing: the target is given under strategy
agents:
  count: 2
  positions: [[-0.5, 0], [0.5, 0]]
  max_step: 0.05

strategy:
  type: track_bearing
  target: {position: [3, 4], velocity: [0.1, 0]}
  sigma_w: 0.4
  sigma_v: 0.2
  group_size: 2

clock: {dt: 0.1}
stop: {max_steps: 500}
