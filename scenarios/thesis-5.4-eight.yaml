# thesis-5.4-eight: gradient-free, fish-school source seeking with eight agents, non-rigid
# (Sec. 5.3.2.1, 5.4.2, Fig. 9-10).
#
# Eight agents on a line in the bowl z = (x-10)^2 + 2(y-10)^2; each moves with eq. (82): a
# perpendicular speed proportional to its own reading and a parallel term that holds the spacing
# a to its left and right neighbours along the line (eq. (77)); nothing controls the offsets
# across the line, so the school bends (non-rigid).
# Thesis outcome: the school reaches the minimum; the neighbour distances along q converge to
# constants (Fig. 10).
name: thesis-5.4-eight
description: Thesis Sec. 5.4, bowl, 8 agents, gradient-free non-rigid fish school (eq. (77)-(84))
seed: 1

field: {kind: bowl, center: [10, 10], weights: [1, 2]}
noise: {kind: relative, percent: 5, distribution: gaussian}

agents:
  positions: [[-1.75, 0], [-1.25, 0], [-0.75, 0], [-0.25, 0], [0.25, 0], [0.75, 0], [1.25, 0], [1.75, 0]]
  max_step: 1.0

strategy:
  type: fish_nonrigid
  k: 0.02
  C: 0.05
  kp: 4.0
  spacing: 0.5         # a
clock: {mode: lockstep, dt: 0.1}
stop: {max_steps: 1500, distance_tolerance: 1.0, require: any}
