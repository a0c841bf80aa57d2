# bowl-latency: the bowl demo with noticeable delivery latency, for the integration tests.
#
# Same field, agents and strategy as `bowl`, but every reading is delayed by a long-tailed
# log-normal time (median 5 ms, sigma 0.5: mean ~5.7 ms, p99 ~16 ms, capped at 50 ms) and
# handed out one whole step late in lock-step (deliver_step = step + 1), so an agent always
# acts on the previous step's reading. 1% of the readings are dropped.
name: bowl-latency
description: Bowl with log-normal latency (median 5 ms) and a one-step delivery delay, 1% dropped
seed: 11

field: {kind: bowl, center: [10, 10], weights: [1, 2]}
noise: {kind: relative, percent: 3}
latency: {kind: lognormal, median_ms: 5, sigma: 0.5, cap_ms: 50, steps: 1, drop: 0.01}

agents:
  count: 3
  region: {min: [0, 0], max: [2, 2]}
  max_step: 0.6

strategy: {type: gradient, step: 0.5, perturbation: 0.05}
clock: {mode: lockstep, dt: 0.1, step_timeout_s: 5}
stop: {max_steps: 250, distance_tolerance: 0.5}
on_agent_exit: continue
