# fault-pause-field: SIGSTOP the field service for 2 s, then SIGCONT.
#
# The setting (every fault-* scenario): thesis-6.3.2-mu1.3 (Sec. 6.3.2, the bowl, noise 5% -> 30%
# at k = 80 -> 5% at k = 250) with five agents instead of three. Without faults the five ask for
# help at k = 85, cooperate as one group of five (n_min: all) from k = 86, switch back on the SNR
# at k = 268 and the run converges at k = 284 (seed 1, over DDS). Every fault fires inside the
# cooperative phase; docs/FAULTS.md has the measured recovery times and the command.
#
# Fault: at step 120 the launcher stops the field service (the world: readings and the lock-step
# clock) for 2 s.
# Expected: every agent waits for the next clock (an agent gives up on the world only after
# --world-timeout, 10 s); the group protocol keeps heartbeating in wall time, so the group stays
# as it is; after SIGCONT the world continues at the same step and the run is the same as without
# the fault (same steps, same trajectories: lock-step), 2 s longer. Converges; zero violations.
name: fault-pause-field
description: Fault run, bowl, 5 agents (thesis-6.3.2-mu1.3 setting), SIGSTOP the field service for 2 s at step 120
seed: 1

field: {kind: bowl, center: [10, 10], weights: [1, 2]}
noise:
  kind: relative
  percent: 5
  distribution: uniform
  schedule:
    - {from_step: 80, percent: 30}
    - {from_step: 250, percent: 5}

agents:
  count: 5
  region: {min: [-16, -16], max: [-14, -14]}
  max_step: 0.6

strategy:
  type: switching
  groups: one  # as the FAULTS.md runs were measured: no request while a peer cooperates
  step: 0.3
  perturbation: 0.05
  memory: 20
  mu: 1.3
  r_c: 20
  filter: kalman
  Q: 1
  W: 100
  V: 1
  P0: 100
  radius: 1.0
  coop_step: 0.15
clock: {mode: lockstep, dt: 0.1}
stop: {max_steps: 600, distance_tolerance: 0.5, require: any}
faults:
  - {kind: pause, step: 120, target: field_service, duration_s: 2}
