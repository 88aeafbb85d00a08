# A loop through the three rooms back to where it began (issue 21): A, B, C's east end,
# C's west end, and A again at the first waypoint, through all three 0.9 m doors. B's and
# C's west waypoints are passed (switch to the next one within the switch distance,
# without stopping); the others are stops. On the way from C's east end to its west end a
# box stands in the middle of the room; C's west poster (the aerial photograph) is 8 m
# away there and seen over the box.
description: a 5-waypoint loop through three rooms and three doors, two of them passed
world: ../worlds/three_rooms.yaml
start: [3.6, 1.3, 160.0]
route:
  - [2.0, 2.25, 180.0]                                        # room A, facing Klimt (west wall)
  - {pose: [8.0, 2.25, 0.0], mode: pass, switch_distance: 0.6}  # room B, facing the mandrill (east wall)
  - [8.0, 6.75, 0.0]                                          # room C east, facing Solvay
  - {pose: [2.0, 6.75, 180.0], mode: pass}                    # room C west, facing the aerial photograph
  - [2.0, 2.25, 180.0]                                        # back in room A, facing Klimt
runs: 10
timeout_s: 600
randomize:
  start: {dx: 0.15, dy: 0.15, dyaw_deg: 5}
