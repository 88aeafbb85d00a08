# A wide box: going round its end turns the poster out of the view for a long detour; the
# navigator estimates it from the motion (3.31) and re-acquires it (§3.5.5).
world: ../worlds/wide_box.yaml
start: [0.0, 0.0, 0.0]
goal: [5.0, 0.0, 0.0]
runs: 10
timeout_s: 180
randomize:
  start: {dx: 0.2, dy: 0.1, dyaw_deg: 5}
  obstacles: [{index: 0, dx: 0.2, dy: 0.1}]
