# thesis-6.4.5-switching: two pairs that merge into a group of four (Sec. 6.4.5, Alg. 6.4.1,
# Fig. 32-34).
#
# Four agents start as two two-agent groups, each with its own EKF and cost V_c (eq. (117));
# each checks the condition of Alg. 6.4.1 with memory r = 20 and K1 = 0, K2 = 1 (the simplified
# form, as Sec. 6.3.1 uses for Alg. 6.1.4; the thesis gives no r, K1, K2 for Sec. 6.4.5); when one
# pair's cost stops falling and then rises, all four merge (filters fused by covariance
# intersection) and track as one group in the optimal four-agent formation.
# Thesis outcome: the switch at step k = 65; the four-agent group's speed estimate approaches the
# target's 0.1 (Fig. 33); the group-target distance converges (Fig. 34).
# Measured over 20 seeds, in process (swarm sweep thesis-6.4.5-switching --seeds 20) / over
# processes (the same with --mode dds): merged in 20/20 / 20/20, first merge step median 25 / 21
# (thesis: 65), final group-target distance median 3.74 / 3.73, estimate error median 0.40 / 0.41.
# The processes merge a few steps earlier: their world draws other noise, and an agent acts on
# the bearings of the step before.
name: thesis-6.4.5-switching
description: Thesis Sec. 6.4.5 (Fig. 32-34), two pairs merge into a four-agent group (Alg. 6.4.1)
seed: 1

field: {kind: bowl}  # not read by track_bearing: the target is given under strategy
agents:
  count: 4
  positions: [[-1.5, 0], [-0.5, 0], [1.5, 0], [2.5, 0]]
  max_step: 0.05

strategy:
  type: track_bearing
  target: {position: [3, 4], velocity: [0.1, 0]}
  sigma_w: 0.4
  sigma_v: 0.2
  group_size: 2
  merge: true
  memory: 20
  K1: 0
  K2: 1

clock: {dt: 0.1}
stop: {max_steps: 500}
