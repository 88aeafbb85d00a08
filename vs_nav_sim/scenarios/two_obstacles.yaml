# Two boxes one behind the other, offset to opposite sides.
world: ../worlds/two_boxes.yaml
start: [0.0, 0.0, 0.0]
goal: [5.0, 0.0, 0.0]
runs: 10
timeout_s: 180
randomize:
  start: {dx: 0.2, dy: 0.15, dyaw_deg: 5}
  obstacles: [{index: 0, dx: 0.15, dy: 0.1}, {index: 1, dx: 0.15, dy: 0.1}]
