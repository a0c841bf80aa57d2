# many-groups-24: self-organisation at scale (Alg. 6.3.1 with several groups at once).
#
# 24 agents in a plume field with four wells. The noise is low in the western half (sigma 0.2)
# and five times higher in the eastern half (sigma 1). An agent whose Razumikhin condition fails
# (Alg. 6.1.4) asks its N_min - 1 nearest free neighbours for help, N_min from its own readings
# by eq. (102) (nmin.variant: exact, the corrected eq. (43); sigma from the detrended readings;
# |dz| = the difference of its last two readings, which in this noise gives N_min of 3-5 for most
# requests, p = 0.5, epsilon = 0.01). Several groups form, run side by side and dissolve on their
# own SNR condition (Alg. 6.2.1) while the others keep exploring alone (strategy.groups: many).
# A request whose N_min is larger than the free agents commits with the free agents it finds
# (Alg. 4.4.4, N < N_min; the commit's reason says so).
# The run ends at max_steps (stop.require: all is not met: some agents keep exploring).
# Measured: docs/SCENARIOS.md.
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
    - {min: [0, -30], max: [30, 30], sigma: 1}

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
  nmin: {variant: exact, p: 0.5, epsilon: 0.01, m: 1.5, estimator: detrended, delta_z: reading_difference}
clock: {mode: lockstep, dt: 0.1}
stop: {max_steps: 400, distance_tolerance: 1.0, require: all}
