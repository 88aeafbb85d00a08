# Three rooms in a ring (issue 21, "Room to room"): A (south-west, x 0..5, y 0..4.5),
# B (south-east, x 5..10, y 0..4.5) and C (north, x 0..10, y 4.5..9), joined by three
# doorways 0.9 m wide: A-B in the wall x = 5 (y 1.8..2.7), B-C and C-A in the wall
# y = 4.5 (x 7.55..8.45 and x 1.55..2.45). One poster per room, C has two (one at each
# end), each facing the place its reference is taken from, 1.95 m in front of it:
#   A: Klimt on A's west wall, seen from (2.0, 2.25) looking west (180 deg)
#   B: the mandrill on B's east wall, seen from (8.0, 2.25) looking east (0 deg)
#   C east: the Solvay photograph on C's east wall, seen from (8.0, 6.75) looking east
#   C west: the aerial photograph on C's west wall, seen from (2.0, 6.75) looking west
# From each of these places its own poster is the only one in view; the next room's is
# behind the robot or behind a partition until it turns or passes the door. Obstacles: a
# box in each room, a cylinder in B 0.8 m beside the A-B door's axis (its surface 0.6 m
# from it), a box in B whose side is 0.7 m beside the B-C door's axis (x = 8), a box in
# the middle of C on the way from its east end to its west end, a cylinder in C.
name: three_rooms
seed: 41
floor: {color: [0.58, 0.52, 0.45], texture: noise, texture_size: 2.5}
walls:
  # the outside
  - {from: [0.0, 0.0], to: [10.0, 0.0], height: 2.5, color: [0.84, 0.84, 0.80], texture: noise, texture_size: 3.0}
  - {from: [10.0, 0.0], to: [10.0, 9.0], height: 2.5, color: [0.86, 0.84, 0.80], texture: noise, texture_size: 3.0}
  - {from: [10.0, 9.0], to: [0.0, 9.0], height: 2.5, color: [0.84, 0.84, 0.80], texture: noise, texture_size: 3.0}
  - {from: [0.0, 9.0], to: [0.0, 0.0], height: 2.5, color: [0.82, 0.84, 0.88], texture: noise, texture_size: 3.0}
  # A | B, the door at y 1.8..2.7
  - {from: [5.0, 0.0], to: [5.0, 1.8], height: 2.5, color: [0.80, 0.78, 0.74], texture: noise, texture_size: 2.0}
  - {from: [5.0, 2.7], to: [5.0, 4.5], height: 2.5, color: [0.80, 0.78, 0.74], texture: noise, texture_size: 2.0}
  # A, B | C, the doors at x 1.55..2.45 (C-A) and 7.55..8.45 (B-C)
  - {from: [0.0, 4.5], to: [1.55, 4.5], height: 2.5, color: [0.78, 0.80, 0.82], texture: noise, texture_size: 2.0}
  - {from: [2.45, 4.5], to: [7.55, 4.5], height: 2.5, color: [0.78, 0.80, 0.82], texture: noise, texture_size: 2.0}
  - {from: [8.45, 4.5], to: [10.0, 4.5], height: 2.5, color: [0.78, 0.80, 0.82], texture: noise, texture_size: 2.0}
posters:
  # 0, room A: on the west wall (its face at x = 0.05), facing east
  - {image: /usr/share/visp-images-data/ViSP-images/Klimt/Klimt.ppm, center: [0.056, 2.25, 1.0], yaw_deg: 0, width: 0.80, height: 0.80}
  # 1, room B: on the east wall (its face at x = 9.95), facing west
  - {image: /usr/share/doc/opencv-doc/examples/data/baboon.jpg, center: [9.944, 2.25, 1.0], yaw_deg: 180, width: 0.80, height: 0.80}
  # 2, room C, east end: facing west
  - {image: /usr/share/visp-images-data/ViSP-images/Solvay/Solvay_conference_1927_Version2_1024x705.jpg, center: [9.944, 6.75, 1.0], yaw_deg: 180, width: 0.90, height: 0.62}
  # 3, room C, west end: facing east
  - {image: /usr/share/doc/opencv-doc/examples/data/aero1.jpg, center: [0.056, 6.75, 1.0], yaw_deg: 0, width: 0.90, height: 0.675}
obstacles:
  # 0, room A: a box by the south wall, off the way from the start to A's poster
  - {type: box, center: [1.4, 0.8], size: [0.7, 0.5, 0.7], yaw_deg: 20, color: [0.60, 0.40, 0.30]}
  # 1, room B: a cylinder 0.8 m beside the A-B door's axis (y = 2.25), its surface 0.6 m from it
  - {type: cylinder, center: [5.85, 1.45], radius: 0.20, height: 0.9, color: [0.30, 0.50, 0.65]}
  # 2, room B: a box by the north wall, its west side (x = 8.7) 0.7 m from the B-C door's axis (x = 8)
  - {type: box, center: [9.0, 3.7], size: [0.6, 0.8, 0.75], yaw_deg: 0, color: [0.45, 0.55, 0.35]}
  # 3, room C: a box in the middle, on the way from C's east end to its west end
  - {type: box, center: [5.0, 6.85], size: [0.8, 0.6, 0.7], yaw_deg: 0, color: [0.60, 0.40, 0.30]}
  # 4, room C: a cylinder near the north wall
  - {type: cylinder, center: [3.6, 8.2], radius: 0.25, height: 1.2, color: [0.55, 0.35, 0.50]}
robot: {start: [3.6, 1.3, 160.0], radius: 0.25}
