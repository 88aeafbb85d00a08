# The thesis room with two boxes leaving a 1.1 m gap on the way (the robot is 0.5 m wide).
name: narrow_gap
seed: 7
floor: {color: [0.62, 0.58, 0.52], texture: noise, texture_size: 2.0}
walls:
  - {from: [-1.5, -2.5], to: [6.5, -2.5], height: 2.5, color: [0.86, 0.85, 0.80], texture: noise, texture_size: 3.0}
  - {from: [6.5, -2.5], to: [6.5, 2.5], height: 2.5, color: [0.90, 0.89, 0.86]}
  - {from: [6.5, 2.5], to: [-1.5, 2.5], height: 2.5, color: [0.86, 0.85, 0.80], texture: noise, texture_size: 3.0}
  - {from: [-1.5, 2.5], to: [-1.5, -2.5], height: 2.5, color: [0.80, 0.82, 0.86], texture: noise, texture_size: 3.0}
posters:
  # on the far wall (its face is at x = 6.45), looking back towards the start
  - {image: posters/starry_night_portrait.jpg, center: [6.44, 0.0, 0.9], yaw_deg: 180, width: 0.558, height: 0.735}
obstacles:
  - {type: box, center: [2.6, 0.95], size: [0.5, 0.8, 0.7], yaw_deg: 0, color: [0.72, 0.52, 0.30]}
  - {type: box, center: [2.6, -0.95], size: [0.5, 0.8, 0.7], yaw_deg: 0, color: [0.55, 0.38, 0.25]}
robot: {start: [0.0, 0.0, 0.0], radius: 0.25}
