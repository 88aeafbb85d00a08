world: worlds/poster_hidden_from_start.yaml
start: [0.0, 0.0, 0.0]
goal: [5.0, 0.0, 0.0]
runs: 1
timeout_s: 120
