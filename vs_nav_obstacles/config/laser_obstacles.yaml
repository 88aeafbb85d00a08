# Defaults of the LaserObstacles nodelet (private parameters). Units in brackets.
isolated_jump: 0.1        # [m] (2.3) a point jumping this much from both neighbours is noise
sef_threshold: 0.2        # [m] Successive Edge Following: neighbours farther apart start a new cluster
min_cluster_points: 3     # [-] smaller clusters are dropped
merge:
  angle_threshold: 0.035  # [rad] angular gap between clusters above which it counts as large (2 deg)
  small_distance: 0.2     # [m] clusters merge across a large angular gap when closer than this
  large_distance: 0.6     # [m] ... and across a small one when closer than this
split_threshold: 0.03     # [m] split-and-merge thr_p of the polygonal chain
refine_segments: true     # least-squares refinement of each polygonal segment (denoises corners)
convex_threshold: 0.03    # [m] thr_p of the convex chain (2.4)
bridge_ratio: 0.8         # [-] a convex chain bridges a concavity only while this far (fraction) from the robot as what it hides
knot_spacing: 0.1         # [m] knots along convex edges longer than this (0 = convex vertices only); the navigator uses 0.3
envelope:
  d0: 0.45                # [m] envelope xi_0 drawn around each spline (markers)
  d_plus: 0.75            # [m] envelope xi_+ (markers)
curve_samples: 10         # [-] samples per spline piece in /obstacles and the markers
base_frame: base_link     # frame of /obstacles; the scan's frame must have a tf to it
transform_timeout: 0.1    # [s] how long to wait for the laser -> base_frame transform
