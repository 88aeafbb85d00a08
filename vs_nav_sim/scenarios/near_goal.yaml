# A cylinder beside the last metre before the goal: avoidance and positioning meet.
world: ../worlds/near_goal.yaml
start: [0.0, 0.0, 0.0]
goal: [5.0, 0.0, 0.0]
runs: 10
timeout_s: 180
randomize:
  start: {dx: 0.2, dy: 0.15, dyaw_deg: 5}
  obstacles: [{index: 0, dx: 0.1, dy: 0.05}]
