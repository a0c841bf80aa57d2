# thesis-6.3.3-p0.90: self-organisation (Sec. 6.3.3, Alg. 6.3.1) with p = 0.90.
#
# Five agents in the light field, step 5 cm. The first agent whose Razumikhin condition fails
# estimates its noise variance from its own readings (eq. (101), as printed: sample variance) and
# N_min from eq. (102) as printed (p = 0.90, epsilon = 50, m = 1.5); it and its N_min - 1 nearest agents form a group (Kalman
# filter, a = 0.2 m) and the others keep exploring individually.
# Thesis outcome: robot G asks for help at k = 8, estimates sigma = 341 and N_min > 2.84, so N_min = 3: a group of three forms and two agents stay individual; the group reaches the source.
# |z(r_k+1) - z(r_k)| is the difference of the last two readings (nmin.delta_z: reading_difference):
# no 5 cm step changes this field by the ~620 the thesis's sigma = 341 and N_min > 2.84 imply, so
# its experiment must have used the noisy measured difference. N_min therefore varies from trial
# to trial, as the thesis's one trial could not show. Seed 45 is a trial like the thesis's: the
# requester asks at k = 8 and estimates sigma = 233, |dz| = 444, N_min > 2.68, so N_min = 3.
# Over 50 seeds (tests/sim, swarm sweep): see docs/SCENARIOS.md. Other estimates (nmin.variant exact,
# estimator detrended, delta_z step_gradient or difference_rms) and their distributions:
# docs/GROUP_FORMATION.md, "Sizing a group".
name: thesis-6.3.3-p0.90
description: Thesis Sec. 6.3.3, light field, 5 agents, Alg. 6.3.1 with p = 0.90, epsilon = 50, m = 1.5
seed: 45

field: {kind: light, source: [2.0, 0.8], scale: 0.5, max: 5000}
noise: {kind: relative, percent: 10, distribution: gaussian}

agents:
  count: 5
  region: {min: [0.2, 0.2], max: [0.8, 1.4]}
  max_step: 0.3

strategy:
  type: switching
  step: 0.05
  perturbation: 0.05
  memory: 5
  request_delay: 1
  groups: one  # the thesis's trial: one group; the other agents never ask (Sec. 6.3.3)
  switch_back: false
  filter: kalman
  Q: 1
  W: 0.01
  V: 0.01
  radius: 0.2
  coop_step: 0.05
  nmin: {variant: thesis, p: 0.90, epsilon: 50, m: 1.5, estimator: sample, delta_z: reading_difference}
clock: {mode: lockstep, dt: 0.1}
stop: {max_steps: 400, distance_tolerance: 0.1, require: any}
