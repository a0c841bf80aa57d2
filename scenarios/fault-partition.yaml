# fault-partition: cut the group in two for 50 steps, then heal.
#
# The setting (every fault-* scenario): thesis-6.3.2-mu1.3 (Sec. 6.3.2, the bowl, noise 5% -> 30%
# at k = 80 -> 5% at k = 250) with five agents instead of three. Without faults the five ask for
# help at k = 85, cooperate as one group of five (n_min: all) from k = 86, switch back on the SNR
# at k = 268 and the run converges at k = 284 (seed 1, over DDS). Every fault fires inside the
# cooperative phase; docs/FAULTS.md has the measured recovery times and the command.
#
# Fault: for steps 120-169 agents {0, 1} and agents {2, 3, 4} do not hear each other's cooperation
# traffic (group protocol, measurements, estimates, switches; poses stay visible, see
# docs/FAULTS.md).
# Expected: each side stops counting the other when the leases expire (0.5 s of the world's steps,
# which go on: every agent still poses). Side {2, 3, 4}
# keeps the group (agent 2 becomes leader and takes the estimate over: 3 >= the observable minimum);
# side {0, 1} is below the minimum and dissolves: both explore individually. After the heal the
# individuals ask for help again when their Razumikhin condition fails. The mission converges;
# zero invariant violations (no agent in two groups).
name: fault-partition
description: Fault run, bowl, 5 agents (thesis-6.3.2-mu1.3 setting), partition {0,1} from {2,3,4} for steps 120-169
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
  - {kind: partition, step: 120, agents: [0, 1], steps: 50}
