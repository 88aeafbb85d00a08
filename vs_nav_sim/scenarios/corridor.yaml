# The corridor: the Klimt poster at its end, a box and a cylinder on alternate sides.
world: ../worlds/corridor.yaml
start: [5.0, 0.0, 0.0]
goal: [10.5, 0.0, 0.0]
runs: 10
timeout_s: 180
randomize:
  start: {dx: 0.2, dy: 0.15, dyaw_deg: 5}
  obstacles: [{index: 1, dx: 0.15, dy: 0.1}, {index: 2, dx: 0.15, dy: 0.05}]
