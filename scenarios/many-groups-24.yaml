# many-groups-24: self-organisation at scale (Alg. 6.3.1 with several groups at once).
#
# 24 agents in a plume field with four wells. The noise is low in the western half and high in
# the eastern half: agents in the west reach their wells alone; agents in the east stop
# converging, ask their nearest free neighbours for help (N_min from their own readings,
# eq. (101)-(102) corrected, MISSION.md errata), and several groups of N_min form, explore
# and dissolve on their own SNR condition (Alg. 6.2.1) while the others keep exploring alone.
name: many-groups-24
description: 24 agents, plume field with four wells, noise high in the east; several N_min groups form and dissolve at once
seed: 1

field:
  kind: plume
  base: 100
  sources:
    - {position: [-10, -6], amplitude: 60, spread: 6}
    - {position: [-10, 6], amplitude: 60, spread: 6}
    - {position: [10, -6], amplitude: 60, spread: 6}
    - {position: [10, 6], amplitude: 60, spread: 6}
noise:
  kind: gaussian
  sigma: 0.2
  regions:
    - {min: [0, -30], max: [30, 30], sigma: 3}

agents:
  count: 24
  region: {min: [-18, -14], max: [18, 14]}
  max_step: 0.6

strategy:
  type: switching
  groups: many
  step: 0.3
  perturbation: 0.05
  memory: 10
  mu: 1.3
  r_c: 10
  filter: kalman
  Q: 1
  W: 9
  V: 1
  P0: 10
  radius: 1.0
  coop_step: 0.3
  nmin: {variant: exact, p: 0.9, epsilon: 0.1, m: 1.5, estimator: detrended, delta_z: step_gradient}
clock: {mode: lockstep, dt: 0.1}
stop: {max_steps: 600, distance_tolerance: 1.0, require: all}
