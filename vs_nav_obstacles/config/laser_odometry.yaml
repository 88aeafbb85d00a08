# vs_nav_obstacles/LaserOdometry (README: "Laser odometry"). /scan + /odom -> /laser_odom.
match:
  max_correspondence: 0.2   # [m] a point farther from the key scan's nearest point has no pair
  max_iterations: 30        # [-] Gauss-Newton iterations of one match
  search_beams: 8           # [-] beams searched either side of the projected one
  min_paired_fraction: 0.4  # [-] a match pairing fewer of the scan's points is refused (the wheels' heading then)
  min_pairs: 40             # [-] ... and one with fewer pairs
  max_rms: 0.05             # [m] ... and one whose point-to-line rms is larger
  huber: 0.03               # [m] residuals beyond are down-weighted
key_max_angle: 0.35         # [rad] turned since the key scan: the current scan becomes the key
key_max_distance: 0.5       # [m] driven since the key scan: ditto
max_heading_gap: 0.1        # [rad] a match turning this much more or less than the wheels since the key is refused
base_frame: base_link
odom_frame: laser_odom      # header.frame_id of /laser_odom (no tf is published)
transform_timeout: 0.1      # [s] waiting for the laser's mount (tf base_frame <- scan frame)
max_scan_age: 0.5           # [s] /laser_odom stops when the last scan processed is older (the laser stopped)
publish_unmatched: false    # true: /laser_odom also over refused or missing scans (the wheels' heading carrying it; as a bridge)
