# Contact between the robot's disc and the world (simulator ground truth).
# Published once when a contact begins; the robot is stopped at its last free pose.
std_msgs/Header header        # stamp: sim time of the contact; frame_id: map
geometry_msgs/Pose2D robot    # robot pose (map) where it stopped, m and rad
geometry_msgs/Point contact   # contact point on the obstacle surface (map), m
string object                 # what was hit, e.g. "obstacle[0]" or "wall[2]"
uint32 count                  # number of collisions since the last reset
