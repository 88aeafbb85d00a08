# A bay of boxes deeper than u_obstacle's, right between the start and the goal, the goal
# 2.6 m behind it (issue "A concave obstacle between the robot and the goal"): one way
# round, not a loop of avoidance, re-acquisition and approach back into the bay.
world: ../worlds/deep_bay.yaml
start: [0.0, 0.0, 0.0]
goal: [5.64, 0.0, 0.0]
poster_size: [1.0, 0.75]
runs: 10
timeout_s: 240
randomize:
  start: {dx: 0.2, dy: 0.2, dyaw_deg: 5}
