# Result of one landmark detection (vs_nav_perception/LandmarkDetector).
std_msgs/Header header     # stamp and frame of the image the detection was computed on
bool found
string reason              # why not found
string method              # "2pt" (constrained RANSAC) or "4pt"
float64[9] G               # reference -> image homography in pixels, row-major
float64[9] H_N             # in normalized coordinates
float64[8] corners         # the reference region's corners in the image: u0 v0 u1 v1 u2 v2 u3 v3 (TL TR BR BL), px
float64[8] reference_region  # the poster's corners in the reference image, px (same order)
uint32 keypoints
uint32 matches
uint32 inliers
uint32 hypotheses          # RANSAC hypotheses
float64 ncc                # the appearance check: ZNCC of the image warped back by G with the reference region (-1: not computed)
bool verified              # found on fewer than min_inliers inliers, the appearance confirming it
float64 ms_features        # SIFT on the image
float64 ms_matching
float64 ms_ransac
float64 ms_total
float64[2] poster_size     # m, the poster's printed width and height as the goal gives them; 0 0: not given (measured from the motion)
uint32 goal_id             # the goal whose reference was used (GoalReference; 0: the launch's reference)
