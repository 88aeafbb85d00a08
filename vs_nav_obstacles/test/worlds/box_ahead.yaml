# One box in front of the robot, nothing else within the laser's 5 m.
name: box_ahead
seed: 3
robot: {start: [0.0, 0.0, 0.0], radius: 0.25}
obstacles:
  - {type: box, center: [2.0, 0.1], size: [0.5, 0.6, 0.7], yaw_deg: 20, color: [0.7, 0.5, 0.3]}
