# vs_nav_perception/StereoOdometry (Appendix B.6). Units in brackets; README "StereoOdometry".
odom_frame: vo_odom         # frame of vo/odom (the first pair's base_link)
base_frame: base_link       # child frame; the left camera's mounting is looked up in tf
publish_tf: false           # also odom_frame -> base_frame on tf (base_link has the wheel odometry's parent already)
max_pair_offset: 0.015      # [s] left and right stamps at most this far apart make a pair (free-running cameras), in [0, 0.1]
bridge_odom_topic: odom     # untrusted pairs are bridged by this wheel odometry's increments ("" = none: hold, then standstill)
bridge_noise: 0.05          # [-] 1-sigma error of a bridging increment, fraction of it
bridge_calibration:         # the wheel odometry's systematic errors learnt from the trusted VO, bridges corrected by them
  enabled: true
  memory: 120.0             # [s] time constant of forgetting
  min_turn: 1.0             # [rad] turned before the turn scale is used
  min_distance: 2.0         # [m] driven before the distance scale and heading drift are used
  max_correction: 0.1       # [-, rad/m] |scale - 1| and |heading drift| at most
hold_time: 0.5              # [s] without bridging, untrusted pairs carry the last velocity this long, then standstill is assumed
velocity_noise: 0.1         # [m/s, rad/s per sqrt(s)] velocity uncertainty added while not trusted
two_d_mode: true            # the robot on a flat floor: each VO step taken as its motion along the floor (z, roll, pitch stay 0)
heading_odom_topic: ""      # a heading source's odometry (laser_odom: the laser odometry's scan-matched heading); "" = the VO's own
heading_max_gap: 0.02       # [rad] a heading source's turn between two pairs this far from the VO's is not believed (re-anchored)
heading_gain: 0.2           # [-] (0, 1] per pair the heading moves this share of the way to the source's (complementary filter; 1 = the source's)
features:
  bucket_cols: 10           # [-] buckets across the image ...
  bucket_rows: 8            # [-] ... and down
  per_bucket: 8             # [-] at most, strongest first (Shi-Tomasi)
  quality: 0.002            # [-] corner response relative to the strongest
  min_distance: 8.0         # [px] between features
  border: 10                # [px] kept free at the edges
tracking:                   # pyramidal Lucas-Kanade on each leg of the circle
  window: 11                # [px] odd (larger windows bias the floor's perspective-distorted patches)
  levels: 3                 # [-] pyramid levels, temporal legs
  stereo_levels: 4          # [-] ... stereo legs (disparities up to max_disparity)
  max_row_error: 1.0        # [px] |v_left - v_right| of a stereo match (rectified pair)
  min_disparity: 0.5        # [px]
  max_disparity: 128.0      # [px]
  circle_tolerance: 0.5     # [px] the circle left_key -> right_key -> right -> left -> left_key closes this well (Fig. B.2)
motion:                     # RANSAC on 3 matches + Gauss-Newton on (B.39)
  ransac_iterations: 100    # [-]
  inlier_threshold: 1.0     # [px] reprojection error in each image
  gauss_newton_iterations: 10
  min_inliers: 20           # [-] fewer: not trusted
  min_inlier_ratio: 0.3     # [-] of the circle matches; fewer: not trusted
  max_speed: 2.0            # [m/s] faster: implausible, not trusted
  max_turn_rate: 3.0        # [rad/s]
  max_dt: 1.0               # [s] between pairs; longer: not trusted, the pair becomes the key pair
window:                     # each new key pair refined against the points of the last key pairs (their poses held; Ceres)
  keys: 2                   # [-] key pairs, the previous one included (1 = off: the fit's pose)
  gate: 2.0                 # [px] an older key pair's circle match is used within this of the prediction (each image)
  iterations: 10            # [-] Levenberg-Marquardt iterations
key:                        # the key pair is renewed when, for the current pair, ...
  min_inlier_ratio: 0.8     # [-] ... the inliers fall below this share of the first fit's against the key pair
  max_distance: 0.4         # [m] ... or it is this far from the key pair
  max_angle: 0.25           # [rad] ... or turned this much
planar_prior:               # base_link moves on the floor along arcs (a differential drive); 0 = that term off
  height_sigma: 0.005       # [m] vertical motion since the key pair
  tilt_sigma: 0.005         # [rad] roll and pitch since the key pair
  lateral_sigma: 0.002      # [m] sideways offset from the arc of its heading change (no slip)
