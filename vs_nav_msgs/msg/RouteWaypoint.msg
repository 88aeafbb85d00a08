# One waypoint of a route (NavigateRoute.action): a reference as NavigateToReference's goal
# takes it, how the route passes it, and where it lies from the waypoint before.
string name                   # for feedback and results (the reference folder's name); may be empty
sensor_msgs/Image reference   # the photograph taken at the waypoint (bgr8, rgb8, mono8)
float64[] region              # px, the poster's corners in it: u0 v0 u1 v1 u2 v2 u3 v3 (TL TR BR BL); [] = the whole image
float64[] poster_size         # m, its printed [width, height]; [] = not given
uint8 STOP=0                  # reach the pose and stop, as NavigateToReference does
uint8 PASS=1                  # hand over to the next waypoint within switch_distance (or switch_ratio), without stopping
uint8 mode
# [x m, y m, yaw rad]: this waypoint's pose in the previous waypoint's frame (for the first:
# in the robot's frame where the route starts), as the odometry measured it when the route
# was taught. The robot drives there on odometry (with the laser avoidance) while it looks for
# this waypoint's poster; visual servoing takes over once it is detected. [] = not known:
# the poster is looked for from where the robot is (OBJECT_RECOGNITION, then SEARCH).
float64[] from_previous
float64 switch_distance       # m, PASS: the hand-over this close to the waypoint (0: the navigator's route/switch_distance)
# PASS: also hand over once the tracked poster's image is this large relative to the
# reference's (linear size, the square root of the areas' ratio: 1 at the waypoint, 0.8 a
# quarter farther from the poster); needs no pose estimate. 0 = not used. (0, 2]
float64 switch_ratio
float64 position_tolerance    # m, STOP: reached this close (0: the navigator's positioning/position_tolerance)
float64 heading_tolerance     # rad, STOP: ... and this (0: positioning/heading_tolerance)
