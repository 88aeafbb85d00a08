# An office: two posters (one a distractor), a U-shaped arrangement of boxes opening
# towards the start, a cylinder and a narrow gap.
name: office
seed: 23
floor: {color: [0.58, 0.50, 0.42], texture: noise, texture_size: 2.5}
walls:
  - {from: [-1.0, -3.0], to: [8.0, -3.0], height: 2.5, color: [0.84, 0.84, 0.80], texture: noise, texture_size: 3.0}
  - {from: [8.0, -3.0], to: [8.0, 3.0], height: 2.5, color: [0.90, 0.88, 0.84]}
  - {from: [8.0, 3.0], to: [-1.0, 3.0], height: 2.5, color: [0.84, 0.84, 0.80], texture: noise, texture_size: 3.0}
  - {from: [-1.0, 3.0], to: [-1.0, -3.0], height: 2.5, color: [0.82, 0.84, 0.88], texture: noise, texture_size: 3.0}
  # a partition leaving a 1.0 m gap near the top wall
  - {from: [5.0, -3.0], to: [5.0, -0.8], height: 1.6, thickness: 0.08, color: [0.70, 0.72, 0.76]}
posters:
  - {image: /usr/share/visp-images-data/ViSP-images/Solvay/Solvay_conference_1927_Version2_1024x705.jpg, center: [7.94, 1.2, 1.0], yaw_deg: 180, width: 0.80, height: 0.551}
  - {image: posters/starry_night_portrait.jpg, center: [3.0, 2.94, 1.0], yaw_deg: -90, width: 0.558, height: 0.735}
obstacles:
  # U opening towards -x (the start)
  - {type: box, center: [3.0, 0.9], size: [0.8, 0.15, 0.6], yaw_deg: 0, color: [0.60, 0.40, 0.30]}
  - {type: box, center: [3.35, 0.3], size: [0.15, 1.05, 0.6], yaw_deg: 0, color: [0.60, 0.40, 0.30]}
  - {type: box, center: [3.0, -0.3], size: [0.8, 0.15, 0.6], yaw_deg: 0, color: [0.60, 0.40, 0.30]}
  - {type: cylinder, center: [6.2, 2.0], radius: 0.22, height: 0.75, color: [0.30, 0.50, 0.65]}
  - {type: box, center: [1.5, -1.8], size: [0.6, 0.6, 0.7], yaw_deg: 35, color: [0.45, 0.55, 0.35]}
robot: {start: [0.0, 0.3, 0.0], radius: 0.25}
