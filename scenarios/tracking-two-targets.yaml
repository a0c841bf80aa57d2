# tracking-two-targets: two targets, four pairs, two merges (beyond the thesis: Sec. 6.4.5 with a
# second target).
#
# Eight agents start as four two-agent groups. Group g (agents 2g, 2g+1) tracks target g mod 2:
# pairs {0,1} and {4,5} the first target, pairs {2,3} and {6,7} the second. Every reading carries
# one bearing per target (eq. (103)). Each target's pairs check the condition of Alg. 6.4.1 on
# their own costs, and merge through the group-formation service into one group of four for that
# target only; the other target's groups go on as they were.
# Measured over 20 seeds, in process (swarm sweep tracking-two-targets --seeds 20) / over processes
# (the same with --mode dds): merged in 20/20 / 20/20 (over processes every run ends as two groups
# of four), first merge step median 22 / 21; target 0: final group-target distance median
# 3.75 / 3.73, estimate error (mean over the 2nd half) 0.39 / 0.41; target 1: 3.76 / 3.73,
# 0.42 / 0.41. A 500-step run of the 8 agent processes takes 6.0-8.1 s.
name: tracking-two-targets
description: Two targets, four pairs; each target's pairs merge into a group of four (Alg. 6.4.1 per target)
seed: 1

field: {kind: bowl}  # not read by track_bearing: the targets are given under strategy
agents:
  count: 8
  positions: [[-1.5, 0], [-0.5, 0], [-1.5, -1], [-0.5, -1], [1.5, 0], [2.5, 0], [1.5, -1], [2.5, -1]]
  max_step: 0.05

strategy:
  type: track_bearing
  targets:
    - {position: [3, 4], velocity: [0.1, 0]}
    - {position: [-2, -5], velocity: [-0.1, 0]}
  sigma_w: 0.4
  sigma_v: 0.2
  group_size: 2
  merge: true
  memory: 20
  K1: 0
  K2: 1

clock: {dt: 0.1}
stop: {max_steps: 500}
