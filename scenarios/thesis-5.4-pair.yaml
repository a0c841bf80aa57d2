# thesis-5.4-pair: gradient-free, fish-school source seeking with two agents (Sec. 5.3.1, 5.4.2).
#
# Two agents in the light field (readings 0-5000, lower is brighter), each moving with
# eq. (58): a perpendicular speed proportional to its own reading (k y + C, eq. (54)), a parallel
# term that keeps the two a = 0.2 m apart (eq. (55)-(56)), no gradient estimate and no shared
# readings: each uses only its own reading and its neighbour's position. Agent 1 switches to
# circular motion when its perpendicular speed drops below epsilon_1 (Sec. 5.3.1.2).
# Thesis outcome: the two robots keep the desired distance and converge to the light source.
name: thesis-5.4-pair
description: Thesis Sec. 5.4, light field, 2 agents, gradient-free fish-school pair (eq. (54)-(58)), a = 0.2
seed: 1

field: {kind: light, source: [2.0, 0.8], scale: 0.5, max: 5000}
noise: {kind: relative, percent: 5, distribution: gaussian}

agents:
  positions: [[1.3, 0.4], [1.5, 0.4]]
  max_step: 0.1

strategy:
  type: fish_two
  k: 0.0001
  C: 0.03
  kp: 2.0
  spacing: 0.2         # a
  epsilon1: 0.08
clock: {mode: lockstep, dt: 0.1}
stop: {max_steps: 600, distance_tolerance: 0.15, require: any}
