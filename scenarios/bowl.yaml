# bowl: the README demo.
#
# The thesis's quadratic bowl z = (x-10)^2 + 2(y-10)^2 (Sec. 6.3.2), minimum z = 0 at (10, 10).
# Three agents start in the box [0, 2] x [0, 2], 11-14 units from the source, and each runs
# individual gradient descent (eq. (49)-(52)): it estimates the gradient from its last moves and
# readings and steps delta_1 = 0.5 against it, with a small random perturbation delta so that its
# moves never line up (the singular case of eq. (50)-(51)).
# The readings carry uniform noise of 3% of the field value (the thesis's noise model, at a level
# individual exploration copes with) and arrive after a constant 2 ms.
# In lock-step an agent gets within 0.5 of the source in about 30-40 steps; the run stops when
# any agent does, or after 150 steps.
name: bowl
description: Thesis bowl z = (x-10)^2 + 2(y-10)^2, 3 agents, individual gradient descent, 3% noise, 2 ms latency
seed: 7

field: {kind: bowl, center: [10, 10], weights: [1, 2]}
noise: {kind: relative, percent: 3, distribution: uniform}
latency: {kind: constant, ms: 2}

agents:
  count: 3
  region: {min: [0, 0], max: [2, 2]}
  max_step: 0.6

strategy: {type: gradient, step: 0.5, perturbation: 0.05}
clock: {mode: lockstep, dt: 0.1, step_timeout_s: 5}
stop: {max_steps: 150, distance_tolerance: 0.5, require: any}
on_agent_exit: continue
