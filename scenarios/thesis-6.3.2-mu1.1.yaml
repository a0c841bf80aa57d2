# thesis-6.3.2-mu1.1: the thesis's complementary simulation (Sec. 6.3.2, Fig. 20-22).
#
# Field z = (x-10)^2 + 2(y-10)^2; three agents; uniform noise of 5% of the field value that rises
# to 30% at step 80 and falls back to 5% at step 250. Each agent seeks the minimum individually
# (eq. (49)-(52)) and asks for cooperation on the simplified Razumikhin condition with memory
# r = 20 (Alg. 6.1.4, Sec. 6.3.1); all three then move as a triangle of radius a whose centre
# follows the cooperative Kalman filter's gradient (eq. (53)); they switch back to individual
# exploration when the average SNR (eq. (99)-(100)) exceeds mu = 1.1 times its value at T_s + r_c
# (Alg. 6.2.1).
# Thesis outcome (mu = 1.1, epsilon = 0.05): several switches (to cooperation at k = 86, 169, 215,
# back at k = 146, 198, 260) and about 400 steps to the source.
name: thesis-6.3.2-mu1.1
description: Thesis Sec. 6.3.2, bowl, 3 agents, noise 5% -> 30% (k=80) -> 5% (k=250), r=20, mu=1.1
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
  count: 3
  region: {min: [-16, -16], max: [-14, -14]}
  max_step: 0.6

strategy:
  type: switching
  step: 0.3            # delta_1 of the individual phase
  perturbation: 0.05
  memory: 20           # r
  mu: 1.1
  r_c: 20
  filter: kalman
  Q: 1
  W: 100
  V: 1
  P0: 100
  radius: 1.0          # a
  coop_step: 0.15      # delta_1 of the group centre
clock: {mode: lockstep, dt: 0.1}
stop: {max_steps: 600, distance_tolerance: 0.5, require: any}
