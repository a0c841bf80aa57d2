field: {kind: bowl}
agents:
  count: 414
  per_process: 2
  region: {min: [0, 0], max: [1, 1]}
