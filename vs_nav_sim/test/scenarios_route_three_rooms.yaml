# The shipped route_three_rooms (scenarios/route_three_rooms.yaml) for the rostest
# nav_route.test: the same world and waypoints, the robot started 0.6 m behind the first
# waypoint, facing its poster, so that the test spends its time on the two room-to-room legs
# (the first leg from the start is the benchmark's).
description: three rooms, three stop waypoints through two 0.9 m doors (started near the first)
world: ../worlds/three_rooms.yaml
start: [2.6, 2.1, 175.0]
route:
  - [2.0, 2.25, 180.0]   # room A, facing the Klimt poster on the west wall
  - [8.0, 2.25, 0.0]     # room B, facing the mandrill on the east wall
  - [8.0, 6.75, 0.0]     # room C, facing the Solvay photograph on the east wall
runs: 1
timeout_s: 400
