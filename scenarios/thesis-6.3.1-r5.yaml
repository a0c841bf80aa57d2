# thesis-6.3.1-r5: switching with a fixed number of agents (Sec. 6.3.1, memory r = 5).
#
# Three agents in the light field (inverse-square of the distance to a bulb; readings 0-5000,
# lower is brighter; arena 2.8 m x 1.6 m, bulb at (2.0, 0.8)) with noisy readings. Each agent
# seeks the light individually (eq. (49)-(52), step 5 cm) and asks for cooperation on the
# simplified Razumikhin condition (rho = epsilon = 0) over its last r = 5 readings; the request
# reaches everyone one step later (the thesis's relay delay), and the three then move as a
# triangle of radius a = 0.2 m whose centre follows the cooperative H-infinity filter (gamma = 3,
# Q = I, W = 0.01 I, V = 0.01 I). The noise never drops, so they never switch back.
# Thesis outcome: switch to cooperation at k = 16 (request at 14), source in about 50 steps.
name: thesis-6.3.1-r5
description: Thesis Sec. 6.3.1, light field, 3 agents, switching with memory r = 5, H-inf gamma=3, a=0.2
seed: 1

field: {kind: light, source: [2.0, 0.8], scale: 0.5, max: 5000}
noise: {kind: relative, percent: 3, distribution: gaussian}

agents:
  count: 3
  region: {min: [0.6, 0.4], max: [1.0, 1.2]}
  max_step: 0.3

strategy:
  type: switching
  step: 0.05           # delta_1, 5 cm
  perturbation: 0.05
  memory: 5
  request_delay: 1
  switch_back: false
  filter: hinf
  gamma: 3
  Q: 1
  W: 0.01
  V: 0.01
  radius: 0.2          # a
  coop_step: 0.05
clock: {mode: lockstep, dt: 0.1}
stop: {max_steps: 400, distance_tolerance: 0.1, require: any}
