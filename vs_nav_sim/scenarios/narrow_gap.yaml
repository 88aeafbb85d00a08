# Two boxes leave a 1.1 m gap on the straight way (the robot is 0.5 m wide, d0 = 0.5 m).
world: ../worlds/narrow_gap.yaml
start: [0.0, 0.0, 0.0]
goal: [5.0, 0.0, 0.0]
runs: 10
timeout_s: 180
randomize:
  start: {dx: 0.2, dy: 0.1, dyaw_deg: 4}
