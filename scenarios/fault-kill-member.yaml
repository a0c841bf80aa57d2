# fault-kill-member: SIGKILL a member of the group mid-cooperation (not the estimator).
#
# The setting (every fault-* scenario): thesis-6.3.2-mu1.3 (Sec. 6.3.2, the bowl, noise 5% -> 30%
# at k = 80 -> 5% at k = 250) with five agents instead of three. Without faults the five ask for
# help at k = 85, cooperate as one group of five (n_min: all) from k = 86, switch back on the SNR
# at k = 268 and the run converges at k = 284 (seed 1, over DDS). Every fault fires inside the
# cooperative phase; docs/FAULTS.md has the measured recovery times and the command.
#
# Fault: at step 120 the launcher kills group_member (the highest-id member of the first live
# group: agent 4).
# Expected: the leader (agent 0) removes agent 4 once DDS reports its pose instance gone or the
# world leaves it behind (~5 s: in lock-step the protocol's lease counts in the world's steps,
# which wait for the dead agent; docs/GROUP_FORMATION.md, "Time"; group event
# member_lost, then "continued": 4 members >= the observable minimum 3, nobody free to recruit),
# the estimator goes on with the four members from the same filter state; the world stalls until
# the field service declares agent 4 gone (DDS lease, 5 s in deploy/cyclonedds.xml) and then goes
# on with four agents. The mission converges (SNR back-switch and the source as without the fault);
# zero invariant violations.
name: fault-kill-member
description: Fault run, bowl, 5 agents (thesis-6.3.2-mu1.3 setting), SIGKILL a group member at step 120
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
  - {kind: kill, step: 120, target: group_member}
