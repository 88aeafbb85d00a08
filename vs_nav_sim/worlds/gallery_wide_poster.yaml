# A gallery: a wide 1.05 x 0.726 m poster (a photograph of a building, OpenCV's sample
# data) on the far wall of a long untextured room; a 2 m wide partition stands across the
# way, so that going round it takes the poster out of the view for a long detour.
name: gallery_wide_poster
seed: 19
floor: {color: [0.60, 0.56, 0.50], texture: noise, texture_size: 2.5}
walls:
  - {from: [-1.5, -3.0], to: [8.5, -3.0], height: 2.6, color: [0.86, 0.86, 0.84]}
  - {from: [8.5, -3.0], to: [8.5, 3.0], height: 2.6, color: [0.89, 0.88, 0.85]}
  - {from: [8.5, 3.0], to: [-1.5, 3.0], height: 2.6, color: [0.86, 0.86, 0.84]}
  - {from: [-1.5, 3.0], to: [-1.5, -3.0], height: 2.6, color: [0.83, 0.85, 0.88]}
posters:
  - {image: /usr/share/doc/opencv-doc/examples/data/building.jpg, center: [8.44, -0.4, 1.05], yaw_deg: 180, width: 1.05, height: 0.726}
obstacles:
  - {type: box, center: [3.2, -0.5], size: [0.4, 2.0, 0.9], yaw_deg: 0, color: [0.55, 0.45, 0.38]}
  - {type: cylinder, center: [5.6, 0.9], radius: 0.25, height: 0.8, color: [0.35, 0.55, 0.45]}
robot: {start: [0.0, 0.0, 0.0], radius: 0.25}
