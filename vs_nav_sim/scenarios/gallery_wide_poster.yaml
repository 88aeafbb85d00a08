# A wide 1.05 x 0.726 m poster in an untextured gallery behind a 2 m partition: a long
# detour with the poster out of view. The size is not given: it is measured from the motion.
world: ../worlds/gallery_wide_poster.yaml
start: [0.0, 0.0, 0.0]
goal: [6.6, -0.4, 0.0]
poster_size: unknown
runs: 10
timeout_s: 200
randomize:
  start: {dx: 0.2, dy: 0.2, dyaw_deg: 5}
  obstacles: [{index: 0, dx: 0.2, dy: 0.15}]
