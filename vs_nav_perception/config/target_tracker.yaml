# Defaults of the TargetTracker nodelet (private parameters). Units in brackets.
odom_topic: odom                # odometry for the estimation: odom (wheel) or vo/odom (visual)
base_frame: base_link
max_odom_age: 0.2               # [s] odometry farther from an image's stamp is not used
camera_rectified: false         # the camera topic is image_rect (image_proc): P used as it comes; false: a raw image with distortion is undistorted (maps computed once)
image_transport: raw            # raw or compressed (camera/image_raw/compressed, JPEG/PNG: a camera on another machine)
frame_buffer: 2.0               # [s] of frames kept to catch up after a detection
redetect_margin: 20.0           # [px] the estimated poster is "in view" this far inside the image
blind_detection_period: 1.0     # [s] between detections while the estimate says out of view or behind (else: every frame while not tracking)
contradiction_distance: 40.0    # [px] a detection this far (mean corner distance) from the estimate contradicts it: logged, the detection wins
tracker:
  max_sample_points: 3000       # [-] template pixels ESM uses per pyramid level
  pyramid_levels: 3             # [-] coarse-to-fine levels of the image
  finest_level: 0               # [-] 0 = full resolution; 1 = stop at half (faster, less precise)
  crop_margin: 0.5              # [-] ESM reads the image in the predicted poster's box grown by this fraction of its size
  refresh_scale: 1.4            # [-] the reference is the template unless the poster is this much larger than in it; a frame template is re-taken when the poster grew by this factor
  max_iterations: 30            # [-] per level
  damping: 0.001                # [-] Levenberg-Marquardt damping of ESM's normal equations
  huber: 20.0                   # [grey levels] residuals beyond it are down-weighted (something in front of the poster); 0 = off
  photometric: true             # estimate the lighting's gain and bias with the homography (auto-exposure)
  max_residual: 40.0            # [grey levels] RMS residual (after gain and bias) above which tracking is lost
  max_scale_change: 1.5         # [-] per frame, of the poster's image area
  min_area: 400.0               # [px^2]
  margin: 0.25                  # [-] fraction of the poster's size its corners may leave the image by
size:                           # the poster's size: the goal's (detector ~poster_size), checked, or measured from the motion
  tolerance: 0.2                # [-] a given size the measurement puts this far off (relative) is replaced by the measured scale
  max_sigma: 0.05               # [-] relative 1-sigma a measurement needs before it is used
  given_sigma: 0.04             # [-] relative 1-sigma of distances from a given size (PnP)
  persist: 5                    # [-] consecutive measurements that must disagree (agree) before a given size is replaced (given back)
  view_margin: 5.0              # [px] only tracked views with all corners this far inside the image are measured
  outlier_gate: 4.0             # [-] a view with more than this times the median view's residual is left out of the fit
  view_spacing: 0.05            # [m] camera motion between the tracked views kept for the measurement
  max_views: 150                # [-] views kept (the oldest go first)
  min_baseline: 0.3             # [m] the kept views' camera centres must spread this far
  bearing_sigma_floor: 0.001    # [rad] smallest corner noise assumed (~0.5 px)
  scale_sigma_floor: 0.03       # [-] smallest relative sigma of a measured size (ESM corner drift the residuals cannot show)
  min_view_spread: 0.15         # [rad] below this spread of viewing directions the azimuth is not fitted (held facing the cameras)
estimation:
  method: auto                  # auto: PnP on the poster's model (3.5.5.1), its size given or measured; homography: pairs of homographies + motion (3.30)
  motion_drift: 0.02            # [-] position uncertainty per metre travelled blind, when the odometry gives no covariance
  heading_drift: 0.01           # [rad/m] heading uncertainty per metre travelled blind, likewise
  turn_drift: 0.02              # [rad/rad] heading uncertainty per radian turned blind, likewise
  plane_from: motion            # motion: least squares s H = R + t n^T/d with the measured (R, t);
                                # decomposition: cv::decomposeHomographyMat, then d by (3.30)
  min_baseline: 0.25            # [m] camera motion between the two frames of a plane estimate
  max_angle_error: 0.15         # [rad] decomposition vs measured motion (decomposition only)
  max_vertical_tilt: 0.2        # [rad] the poster's normal must be this close to horizontal (decomposition only)
  max_estimates: 20             # [-] plane estimates averaged
