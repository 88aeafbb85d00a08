# The office: a U of boxes opening towards the robot stands in the way to the Solvay
# poster; a cylinder stands 0.8 m beside the goal.
world: ../worlds/office.yaml
start: [0.0, 0.3, 8.0]
goal: [6.4, 1.2, 0.0]
runs: 10
timeout_s: 180
randomize:
  start: {dx: 0.2, dy: 0.15, dyaw_deg: 4}
