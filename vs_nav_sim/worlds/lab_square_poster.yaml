# A lab like the thesis's, but with a square 0.9 x 0.9 m poster (a natural image, the
# mandrill of OpenCV's sample data) on the far wall, untextured walls, and a cylinder then
# a box across the way: the poster is lost going round the first and again round the
# second, far from where it was last seen.
name: lab_square_poster
seed: 11
floor: {color: [0.55, 0.52, 0.47], texture: noise, texture_size: 2.0}
walls:
  - {from: [-1.5, -3.0], to: [7.5, -3.0], height: 2.5, color: [0.88, 0.87, 0.83]}
  - {from: [7.5, -3.0], to: [7.5, 3.0], height: 2.5, color: [0.90, 0.89, 0.86]}
  - {from: [7.5, 3.0], to: [-1.5, 3.0], height: 2.5, color: [0.88, 0.87, 0.83]}
  - {from: [-1.5, 3.0], to: [-1.5, -3.0], height: 2.5, color: [0.84, 0.86, 0.88]}
posters:
  - {image: /usr/share/doc/opencv-doc/examples/data/baboon.jpg, center: [7.44, 0.3, 1.0], yaw_deg: 180, width: 0.9, height: 0.9}
obstacles:
  - {type: cylinder, center: [1.9, 0.05], radius: 0.3, height: 0.8, color: [0.30, 0.50, 0.65]}
  - {type: box, center: [3.9, 0.45], size: [0.6, 1.2, 0.7], yaw_deg: 10, color: [0.72, 0.52, 0.30]}
robot: {start: [0.0, 0.0, 0.0], radius: 0.25}
