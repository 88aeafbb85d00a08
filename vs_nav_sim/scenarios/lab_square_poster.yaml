# A square 0.9 x 0.9 m poster (not the thesis's size) in an untextured lab, a cylinder then
# a box across the way: two losses, the second far from where the poster was last seen.
world: ../worlds/lab_square_poster.yaml
start: [0.0, 0.0, 0.0]
goal: [5.6, 0.3, 0.0]
poster_size: [0.9, 0.9]
runs: 10
timeout_s: 200
randomize:
  start: {dx: 0.2, dy: 0.2, dyaw_deg: 6}
  obstacles: [{index: 0, dx: 0.15, dy: 0.15}, {index: 1, dx: 0.15, dy: 0.15}]
