# Fault test: a tall screen right in front of the start hides the poster from every
# heading the search can turn to; the goal (where the reference is rendered) sees it.
name: poster_hidden_from_start
seed: 7
floor: {color: [0.62, 0.58, 0.52], texture: noise, texture_size: 2.0}
walls:
  - {from: [-1.5, -2.5], to: [6.5, -2.5], height: 2.5, color: [0.86, 0.85, 0.80], texture: noise, texture_size: 3.0}
  - {from: [6.5, -2.5], to: [6.5, 2.5], height: 2.5, color: [0.90, 0.89, 0.86]}
  - {from: [6.5, 2.5], to: [-1.5, 2.5], height: 2.5, color: [0.86, 0.85, 0.80], texture: noise, texture_size: 3.0}
  - {from: [-1.5, 2.5], to: [-1.5, -2.5], height: 2.5, color: [0.80, 0.82, 0.86], texture: noise, texture_size: 3.0}
posters:
  - {image: ../../worlds/posters/starry_night_portrait.jpg, center: [6.44, 0.0, 0.9], yaw_deg: 180, width: 0.558, height: 0.735}
obstacles:
  - {type: box, center: [0.9, 0.0], size: [0.2, 2.4, 2.2], yaw_deg: 0, color: [0.40, 0.42, 0.45]}
robot: {start: [0.0, 0.0, 0.0], radius: 0.25}
