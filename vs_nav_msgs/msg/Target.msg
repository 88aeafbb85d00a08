# The visual target (the poster), owned by vs_nav_perception/TargetTracker.
std_msgs/Header header     # stamp of the image; frame camera_optical
uint8 TRACKING=0           # ESM tracks the poster in this image
uint8 ESTIMATED=1          # out of view: homography recovered from the camera's motion (thesis 3.31)
uint8 LOST=2               # no estimate (never seen, plane unknown, or no odometry)
uint8 BEHIND_CAMERA=3      # the estimated poster plane is behind the camera: no corners
uint8 status
string reason              # why not TRACKING
float64[9] G               # reference -> current homography, pixels, row-major (TRACKING, ESTIMATED)
float64[9] H_N             # in normalized coordinates
float64[8] corners         # the poster's corners in the image, px: u0 v0 u1 v1 u2 v2 u3 v3 (TL TR BR BL)
float64[8] corners_normalized  # the same, normalized (x = K^-1 m)
bool plane_known
geometry_msgs/Vector3 plane_normal  # in the current camera frame (unit), when known
float64 plane_distance     # m, when known
float64 quality            # 0..1
float64 time_since_seen    # s since the last TRACKING frame (-1: never seen)
float64 position_sigma     # m, 1-sigma of the estimated poster's centre (ESTIMATED, BEHIND_CAMERA); -1 otherwise
float64 bearing_sigma      # rad, 1-sigma of the estimated poster's bearing from the camera; -1 otherwise
float64[2] poster_size     # m, width and height of the poster's model the estimation uses; 0 0 while unknown
string size_source         # unknown | given | measured | given, corrected by the measurement
float64 scale_sigma        # relative 1-sigma of the poster's scale (every distance to it)
time last_detection        # stamp of the image of the newest detection the tracker received, found or not (0: none)
uint32 goal_id             # the goal whose poster this is (GoalReference; 0: the launch's reference)
