# Defaults of the TargetTracker nodelet (private parameters). Units in brackets.
odom_topic: odom                # odometry for the estimation: odom (wheel) or vo/odom (visual)
base_frame: base_link
max_odom_age: 0.2               # [s] odometry farther from an image's stamp is not used
request_period: 0.5             # [s] between detection requests
frame_buffer: 2.0               # [s] of frames kept to catch up after a detection
redetect_margin: 20.0           # [px] the estimated poster must be this far inside the image to re-detect
tracker:
  max_sample_points: 3000       # [-] template pixels used by ESM
  pyramid_levels: 2             # [-]
  finest_level: 0               # [-] 0 = full resolution; 1 = stop at half (~2x faster, 1-2 px worse)
  crop_margin: 0.6              # [-] ESM works in a window this fraction of the poster larger on each side
  refresh_scale: 1.4            # [-] re-take the template when the poster grew or shrank by this factor
  max_iterations: 30            # [-] per level
  lambda: 0.001                 # [-] ESM gain
  max_residual: 40.0            # [grey levels] RMS residual above which tracking is lost
  max_scale_change: 1.5         # [-] per frame, of the poster's image area
  min_area: 400.0               # [px^2]
  margin: 0.25                  # [-] fraction of the poster's size its corners may leave the image by
estimation:
  method: homography            # homography (thesis 3.30-3.31) or known_target (PnP, 3.5.5.1)
  target_width: 0.558           # [m] known_target only
  target_height: 0.735          # [m]
  plane_from: motion            # motion: least squares s H = R + t n^T/d with the measured (R, t);
                                # decomposition: cv::decomposeHomographyMat, then d by (3.30)
  min_baseline: 0.25            # [m] camera motion between the two frames of a plane estimate
  max_angle_error: 0.15         # [rad] decomposition vs measured motion (decomposition only)
  max_vertical_tilt: 0.2        # [rad] the poster's normal must be this close to horizontal (decomposition only)
  max_estimates: 20             # [-] plane estimates averaged
