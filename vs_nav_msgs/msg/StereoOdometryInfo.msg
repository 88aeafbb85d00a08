# vs_nav_perception/StereoOdometry: what one stereo pair gave (vo/info, one per pair).
std_msgs/Header header        # the pair's stamp; frame_id: the VO's odometry frame
bool trusted                  # this pair's motion is a good fit; false: bridged, held, or standstill
bool holding                  # not trusted and the last velocity carried on (within hold_time)
bool bridged                  # not trusted and bridged by the wheel odometry's increment (~bridge_odom_topic)
bool new_key                  # this pair became the key pair the next ones are matched against
bool heading_aided            # the pose's heading is the heading source's (~heading_odom_topic); false: the VO's own turns
string reason                 # why not trusted ("" when trusted)
int32 key_points              # points of the key pair (detected, matched in its right image)
int32 circle_matches          # ... whose circle left_key -> right_key -> right -> left -> left_key closed (Fig. B.2)
int32 inliers                 # ... that fit the motion (B.39)
float64 rms                   # px: reprojection RMS over the inliers
float64 processing_ms         # wall time spent on this pair
float64 pair_offset             # s: the right image's stamp minus the left's (0 for a hardware-synchronised pair)
