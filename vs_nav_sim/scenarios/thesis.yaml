# The thesis's experiment (§3.5.6, Fig. 3.12): a box between the start and the poster.
world: ../worlds/thesis_experiment.yaml
start: [0.0, 0.0, 0.0]
goal: [5.0, 0.0, 0.0]
runs: 10
timeout_s: 180
randomize:
  start: {dx: 0.2, dy: 0.2, dyaw_deg: 8}
  obstacles: [{index: 0, dx: 0.2, dy: 0.15}]
