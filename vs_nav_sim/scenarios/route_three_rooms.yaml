# Room to room to room (issue 21): three stop waypoints in the three_rooms world, each
# 1.95 m in front of its room's poster, facing it. The robot starts in room A (not at the
# first waypoint), reaches A's poster (Klimt, west wall), turns round and drives east
# through the A-B door (the cylinder 0.8 m beside its axis) to B's poster (the mandrill,
# east wall), then north through the B-C door to C's east poster (Solvay), which it sees
# only once it has passed that door and turned east.
description: three rooms, three stop waypoints through two 0.9 m doors
world: ../worlds/three_rooms.yaml
start: [3.6, 1.3, 160.0]
route:
  - [2.0, 2.25, 180.0]   # room A, facing the Klimt poster on the west wall
  - [8.0, 2.25, 0.0]     # room B, facing the mandrill on the east wall
  - [8.0, 6.75, 0.0]     # room C, facing the Solvay photograph on the east wall
runs: 10
timeout_s: 400
randomize:
  start: {dx: 0.15, dy: 0.15, dyaw_deg: 5}
