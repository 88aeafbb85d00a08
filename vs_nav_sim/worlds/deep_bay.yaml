# A deep bay: three boxes (arms 1.4 m deep, 1.8 m apart inside, opening towards the start)
# stand right between the start and an aerial photograph 7.4 m away; the goal is 2.6 m
# behind the bay's back. The convex chain bridges the bay; the straight way to the poster
# and the approach to the goal both run into it, from either side, until it is passed.
name: deep_bay
seed: 29
floor: {color: [0.56, 0.52, 0.46], texture: noise, texture_size: 2.0}
walls:
  - {from: [-1.5, -3.0], to: [7.5, -3.0], height: 2.5, color: [0.86, 0.86, 0.82], texture: noise, texture_size: 3.0}
  - {from: [7.5, -3.0], to: [7.5, 3.0], height: 2.5, color: [0.90, 0.89, 0.85]}
  - {from: [7.5, 3.0], to: [-1.5, 3.0], height: 2.5, color: [0.86, 0.86, 0.82], texture: noise, texture_size: 3.0}
  - {from: [-1.5, 3.0], to: [-1.5, -3.0], height: 2.5, color: [0.84, 0.86, 0.88]}
posters:
  - {image: /usr/share/doc/opencv-doc/examples/data/aero1.jpg, center: [7.44, 0.0, 1.1], yaw_deg: 180, width: 1.0, height: 0.75}
obstacles:
  # the back, then the two arms towards -x
  - {type: box, center: [3.115, 0.0], size: [0.15, 2.1, 0.6], yaw_deg: 0, color: [0.62, 0.42, 0.30]}
  - {type: box, center: [2.34, 0.975], size: [1.4, 0.15, 0.6], yaw_deg: 0, color: [0.62, 0.42, 0.30]}
  - {type: box, center: [2.34, -0.975], size: [1.4, 0.15, 0.6], yaw_deg: 0, color: [0.62, 0.42, 0.30]}
robot: {start: [0.0, 0.0, 0.0], radius: 0.25}
