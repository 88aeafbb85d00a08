# The robot starts turned so that the poster is at the edge of the view (26 deg of the
# camera's 30 deg half angle), with the thesis's box in the way.
world: ../worlds/thesis_experiment.yaml
start: [0.0, 0.0, 26.0]
goal: [5.0, 0.0, 0.0]
runs: 10
timeout_s: 180
randomize:
  start: {dx: 0.1, dy: 0.1, dyaw_deg: 2}
