# Defaults of the simulator node (private parameters, ~name). Units in brackets.
# Every value here equals the built-in default; see README.md for what each one does.
rate_factor: 1.0            # [-] sim seconds per wall second; 0 = as fast as possible
seed: -1                    # [-] noise seed; -1 = the world file's seed
physics_rate: 200.0         # [Hz] command, integration, odometry and collision step
odom_rate: 50.0             # [Hz] /odom, tf odom->base_link, /ground_truth/odom
cmd_timeout: 0.5            # [s] no cmd_vel for this long -> the base brakes to a stop
near_clip: 0.3              # [m] camera near clip plane (>= 0.1)
far_clip: 60.0              # [m] camera far clip plane
publish_map_odom_tf: true   # tf map->odom from the ground truth (for viewing only)
publish_ground_truth: true  # /ground_truth/odom and /ground_truth/path

robot:
  max_v: 0.6                # [m/s]
  max_w: 1.5                # [rad/s]
  max_acc_v: 1.0            # [m/s^2]
  max_acc_w: 3.0            # [rad/s^2]

odometry:
  linear_scale: 1.01        # [-] reported / true distance
  angular_scale: 1.02       # [-] reported / true rotation
  heading_drift: 0.005      # [rad/m] heading error added per metre travelled
  linear_noise: 0.01        # [m/sqrt(m)] random walk of the distance
  angular_noise: 0.01       # [rad/sqrt(rad)] random walk of the heading

camera:
  enabled: true
  rate: 30.0                # [Hz]
  width: 640                # [px]
  height: 480               # [px]
  fx: 554.0                 # [px]
  fy: 554.0                 # [px]
  cx: 319.5                 # [px] (ROS convention: pixel centres at integers)
  cy: 239.5                 # [px]
  x: 0.0                    # [m] mounting in base_link
  y: 0.0                    # [m]
  z: 0.9                    # [m]
  yaw: 0.0                  # [rad]; pitch and roll are zero by construction
  noise_stddev: 0.0         # [grey levels] Gaussian pixel noise
  distortion: [0.0, 0.0, 0.0, 0.0, 0.0]  # [-] plumb_bob k1 k2 p1 p2 k3 applied to the image and in camera_info (zeros: a pinhole)

stereo:
  enabled: true
  rate: 15.0                # [Hz]
  width: 640
  height: 480
  fx: 554.0
  fy: 554.0
  cx: 319.5
  cy: 239.5
  baseline: 0.12            # [m]
  right_stamp_offset: 0.0   # [s] added to the right view's stamp (two free-running cameras), within ±0.1
  x: 0.0                    # [m] the LEFT camera in base_link
  y: 0.06                   # [m] (default: baseline / 2, the pair centred on the axis)
  z: 0.9                    # [m]
  yaw: 0.0                  # [rad]
  mono: true                # publish mono8 (true) or bgr8 (false)
  noise_stddev: 0.0         # [grey levels]

laser:
  enabled: true
  rate: 10.0                # [Hz]
  beams: 683                # [-] Hokuyo URG-04LX: 683 steps of 360/1024 deg = 239.8 deg
  angle_increment: 0.006135923151542565   # [rad] 2 pi / 1024 (0.352 deg)
  # angle_min defaults to -(beams - 1) / 2 * angle_increment (a scan centred ahead)
  range_min: 0.02           # [m]
  range_max: 5.0            # [m]
  range_noise: 0.01         # [m] std. dev. of Gaussian range noise
  outlier_rate: 0.005       # [-] fraction of beams replaced by a uniform random range
  x: 0.2                    # [m] mounting in base_link
  y: 0.0
  z: 0.3
  yaw: 0.0
  upside_down: false        # mounted upside down (roll pi): the scan as such a laser gives it, the roll in tf
