# thesis-6.4.5-four: bearings-only tracking by one four-agent group (Sec. 6.4.5, Fig. 31).
#
# As thesis-6.4.5-pair with four agents in the Fisher-information-optimal formation of
# eq. (116), flipped to the group's side of the target (Fig. 29 (b)): bearings fanned pi/4 apart.
# Thesis outcome (Fig. 31): the same approach as the pair with visibly smaller estimation error
# ("the error in the estimates is reduced by increasing the number of agents in a group").
# Measured over 20 seeds, in process (swarm sweep thesis-6.4.5-four --seeds 20) / over processes
# (the same with --mode dds): final group-target distance median 4.12 / 4.11, estimate error
# (mean over the second half) median 0.43 / 0.44 (the pair: 0.50 / 0.58).
name: thesis-6.4.5-four
description: Thesis Sec. 6.4.5 (Fig. 31), one group of four tracks a target at speed 0.1, sigma_w = 0.4
seed: 1

field: {kind: bowl}  # not read by track_bearing: the target is given under strategy
agents:
  count: 4
  positions: [[-0.75, 0], [-0.25, 0], [0.25, 0], [0.75, 0]]
  max_step: 0.05

strategy:
  type: track_bearing
  target: {position: [3, 4], velocity: [0.1, 0]}
  sigma_w: 0.4
  sigma_v: 0.2
  group_size: 4

clock: {dt: 0.1}
stop: {max_steps: 500}
