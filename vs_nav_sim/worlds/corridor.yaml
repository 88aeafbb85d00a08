# A long corridor with a poster at its end and obstacles of both kinds along it.
name: corridor
seed: 11
floor: {color: [0.50, 0.52, 0.55], texture: noise, texture_size: 1.5}
walls:
  - {from: [-1.0, -1.2], to: [12.0, -1.2], height: 2.6, color: [0.80, 0.78, 0.72], texture: noise, texture_size: 2.0}
  - {from: [12.0, -1.2], to: [12.0, 1.2], height: 2.6, color: [0.92, 0.92, 0.90]}
  - {from: [12.0, 1.2], to: [-1.0, 1.2], height: 2.6, color: [0.76, 0.80, 0.78], texture: noise, texture_size: 2.0}
  - {from: [-1.0, 1.2], to: [-1.0, -1.2], height: 2.6, color: [0.80, 0.80, 0.80]}
posters:
  - {image: /usr/share/visp-images-data/ViSP-images/Klimt/Klimt.ppm, center: [11.94, 0.0, 0.9], yaw_deg: 180, width: 0.60, height: 0.60}
obstacles:
  - {type: cylinder, center: [3.0, 0.35], radius: 0.18, height: 0.9, color: [0.30, 0.45, 0.70]}
  - {type: box, center: [6.0, -0.5], size: [0.5, 0.6, 0.8], yaw_deg: 0, color: [0.70, 0.45, 0.25]}
  - {type: cylinder, center: [8.5, 0.55], radius: 0.15, height: 1.2, color: [0.35, 0.60, 0.35]}
robot: {start: [0.0, 0.0, 0.0], radius: 0.25}
