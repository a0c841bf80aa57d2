,eed: 1
agents: {positions: [[0, 0]]}
