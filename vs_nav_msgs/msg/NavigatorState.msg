# The navigator's state, published every control cycle (vs_nav_control/Navigator).
std_msgs/Header header          # the cycle's time; frame odom
string behaviour                # OBJECT_RECOGNITION ODOMETRIC_LEG GOAL_DRIVEN COLLISION_AVOIDANCE TARGET_REACQUISITION SEARCH GOAL_REACHED FAILED
int32 route_waypoint            # a route's current waypoint (0-based; it changes at each hand-over); -1: no route (a single goal)
int32 route_waypoints           # how many the route has (0: no route)
string last_transition          # "FROM -> TO: cause" of the last change of behaviour
float64 last_transition_time    # s (stamp) of that change
string controller               # the active controller ("ibvs:IJP", "positioning:axis", "blend", "avoidance", "reacquisition", "search", "stop ...")
string missing                  # inputs missing or stale ("odometry", "laser", "camera"), comma-separated; "" = all fresh
string rejected                 # the last input refused and why
string failure                  # FAILED: why
bool emergency_stop             # the laser saw something in the robot's way: stopped
geometry_msgs/Twist cmd         # what was sent on cmd_vel
float64 v_go                    # goal-driven command, m/s and rad/s
float64 w_go
float64 v_co                    # avoidance command
float64 w_co
float64 lambda                  # blending weight (2.12)
bool avoidance_active
bool escape                     # (2.15), or the virtual line's (§3.5.5.3) when virtual_used
bool virtual_used
float64 w_virtual
bool clockwise                  # going round the obstacle clockwise
int32 avoidance_obstacle        # the obstacle avoided, an identity kept across episodes (-1: none)
int32 avoidance_episodes        # avoidance episodes on that obstacle so far
bool end_blocked                # the escape holds but the approach would meet the obstacle being passed: avoidance goes on
bool model_free                 # inside the concave part of the obstacle (its convex model gives no way round): model-free steps towards its opening
float64 delta_obs               # (2.10): signed distance to the obstacle curve, m
float64 delta                   # ... to the envelope xi0, m
float64 alpha                   # rad
float64 chi                     # curvature of xi0, 1/m
float64 feature_error           # |s - s*| (normalized), -1 without features
bool goal_pose_known
geometry_msgs/Pose2D goal_pose  # the robot in the goal frame (m, m, rad), when known
int32 positioning_step
bool collision_predicted
float64 collision_time          # s ahead, -1 when none
geometry_msgs/Pose2D robot      # in odom
float64 cycle_us                # wall time of the control cycle, microseconds
float64 image_latency           # s (ROS time) from the stamp of the image whose target triggered this cycle to its command; -1 for timer cycles
bool request_detection          # looking for the poster (OBJECT_RECOGNITION, TARGET_REACQUISITION, SEARCH, confirming the goal): detector/request every cycle
string goal_check               # at the goal by the pose: why the image has not confirmed it (the last time); "" otherwise
