# Defaults of the Navigator nodelet (private parameters). Units in brackets. Every value
# equals the built-in default; README.md says what each one does.
rate: 20.0                  # [Hz] control cycles
wait_for_goal: true         # idle (no cmd_vel at all) until a goal comes through the action navigate_to_reference; false: drive to the launch's reference at once (the simulator's path)
reference_timeout: 15.0     # [s] a goal fails when the detector has not answered on its reference within this
odom_topic: odom            # odometry: odom (wheel) or vo/odom (visual)
odom_frame: odom            # frame of the markers
robot_radius: 0.25          # [m]
base_frame: base_link       # the robot's frame: tf from it to the camera's frame gives the mounting
camera:                     # the camera's optical centre in base_link (optical axis along x)
  from_tf: true             # the mounting from tf (base_frame -> the camera_info's frame); false: t_x, t_y, height below
  max_misalignment: 0.035   # [rad] the optical axis may be this far off straight ahead and level (beyond: refused)
  t_x: 0.0                  # [m] ahead of the wheel axis
  t_y: 0.0                  # [m] to the left
  height: 0.9               # [m]
half_fov: 0.523             # [rad] horizontal half angle of view; replaced by camera/camera_info when it arrives
view_margin: 0.05           # [rad] the poster is kept this far inside the view while positioning
servo:                      # goal-driven visual servoing (3.12)-(3.26)
  law: IJP                  # IJP IJPU IJC IJCU PBVS HVS
  lambda: 0.6               # [1/s]
  v_max: 0.3                # [m/s]
  profiled: true            # v = v_max tanh(|e| / e_ref) (true) or v_max (false)
  e_ref: 0.15               # [normalized]
  z_bar: 2.0                # [m] uniform depth of IJPU / IJCU, and of every law until the plane is known
  w_max: 1.0                # [rad/s]
feature_tolerance: 0.005    # [normalized] goal reached by IBVS alone (positioning/scheme: none)
reached:                    # a positioning that ends at the goal by its pose: the image must agree
  feature_tolerance: 0.05   # [normalized] |s - s*| of the tracked corners for GOAL_REACHED; farther: refused, positioning goes on
  wait: 3.0                 # [s] the poster not tracked: standing still asking for detection, then OBJECT_RECOGNITION
  settle: 0.2               # [s] after the stop at the goal before an image counts as taken still: only such an image confirms
  max_refusals: 3           # [-] endings the image refused; one more: FAILED
positioning:                # ending at the goal pose
  scheme: axis              # axis, four_step, spherical (§3.6.4.5 on spherical features) or none
  distance: 2.0             # [m] positioning takes over from IBVS this close to the goal (once the pose is known) ...
  check_time: 60.0          # [s] ... if this much of its manoeuvre, rolled out, is clear of the laser's points (0: no check); IBVS goes on meanwhile
  force_distance: 0.5       # [m] ... and this close whatever the roll-out
  k_rho: 0.4                # [1/s]
  v_min: 0.03               # [m/s]
  v_max: 0.25               # [m/s]
  w_max: 0.6                # [rad/s]
  lookahead: 0.3            # [m] axis: line-of-sight distance
  max_heading: 0.8          # [rad] axis: heading off the axis (the view window bounds it further)
  k_theta: 1.5              # [1/s] axis: heading gain
  backup_distance: 0.4      # [m] axis: backing up beside the goal, at least ...
  max_backup_distance: 0.8  # [m] ... and at most
  max_backups: 3            # [-] then the four steps
  max_backup_lateral: 0.1   # [m] arriving farther beside the goal: the four steps
  lambda: 0.8               # [1/s] four_step: rotation gain
  k_line: 2.0               # [1/m] four_step: (2.11) gain of step 4
  lateral_tolerance: 0.03   # [m] four_step: skip steps 1-2 below; both: below it, once the manoeuvres are spent, the positioning ends (settled)
  rotation_tolerance: 0.02  # [rad] four_step: end of a rotation step
  position_tolerance: 0.01  # [m] goal reached
  heading_tolerance: 0.01   # [rad] goal reached
  spherical_distance: 1.5   # [m] spherical: the virtual points' plane ahead of the goal
  spherical_size: 0.3       # [m] spherical: half size of their square (scales the features only)
avoidance:                  # thesis §2.4
  method: path_following    # path_following (2.11) or potential_field (2.16)-(2.19)
  switching: smooth         # smooth (2.14) or direct (2.13)
  d0: 0.5                   # [m] envelope xi_0 followed (robot radius + margin)
  d_plus: 1.0               # [m] envelope xi_+, edge of the danger zone
  d_e: 0.3                  # [m] (2.14) ramp start after the escape
  d_switch: 0.0             # [m] (2.13) switching distance; 0 = d0 + v / w_max
  k: 4.0                    # [1/m] (2.11) gain
  k_virtual: 0.5            # [1/m] the virtual straight line's gain (§3.5.5.3)
  v: 0.2                    # [m/s] linear velocity while avoiding
  w_max: 1.0                # [rad/s]
  k1: 0.02                  # [m^2] (2.16)-(2.17)
  k2: 1.0                   # [1/m] (2.16)-(2.17)
  kv: 0.5                   # (2.19)
  kw: 2.0                   # (2.19)
  Dx: 0.5                   # [m] (2.19)
  margin: 0.05              # [m] collision prediction clearance beyond robot_radius
  horizon: 3.0              # [s] collision prediction horizon
  dt: 0.2                   # [s] prediction step
  reid_gate: 0.4            # [m] re-identification of the followed obstacle across scans
  switch_margin: 0.15       # [m] a clearly closer obstacle takes over
  end_clearance: 0.0        # [m] the end needs the goal-driven motion predicted this clear; 0 = d0
  end_horizon: 12.0         # [s] ... and clear of the obstacle being passed (all of it seen) over this long a roll-out
  side_memory: 20.0         # [s] an avoidance beginning this soon after one on the same obstacle goes round the same side
  same_obstacle_gate: 0.15  # [m] two models are of one obstacle when a point of one is this close to one of the other
  max_hull_extent: 4.0      # [m] parts are one obstacle (their hull followed) only while that hull is at most this long
  model_free_horizon: 2.0   # [s] inside a concavity (no way round by the convex model): dynamic-window samples rolled out this long
  handover_time: 1.0        # [s] lambda falls to 0 over this after the end
  max_speed: 0.5            # [m/s] no goal-driven command is faster (bounds the points the prediction looks at)
safety:
  v_max: 0.4                # [m/s]
  w_max: 1.0                # [rad/s]
  acc_v: 0.8                # [m/s^2]
  acc_w: 2.0                # [rad/s^2]
  stop_margin: 0.05         # [m] emergency stop: beyond robot_radius ...
  stop_time: 0.4            # [s] ... along the motion over this time
reacquisition:              # (3.27)-(3.29)
  lambda_h: 0.8             # [1/s]
  thr_hc: 0.05              # [normalized] ends when |x_mc| < thr_HC
  timeout: 20.0             # [s] then SEARCH
  max_sigma: 0.35           # [rad] turns to an estimate only while its bearing sigma is below; else SEARCH
recognition_timeout: 10.0   # [s] in OBJECT_RECOGNITION before SEARCH (the detector needs a few s at start-up)
estimation_grace: 1.0       # [s] GOAL_DRIVEN continues on an estimated target
positioning_blind_time: 30.0  # [s] positioning goes on with the poster out of view, on odometry
search:
  speed: 0.4                # [rad/s]
  step: 0.6                 # [rad] turned between pauses
  pause: 1.5                # [s] still, for the detector
  settle: 0.25              # [s] a pause ends when a detection looked at a frame taken this long after the turn stopped
  max_angle: 6.283185307    # [rad] (2 pi) more fails
leg:                        # a route's odometric leg: towards the next waypoint by odometry while its poster is unseen
  speed: 0.3                # [m/s] forward, facing the leg's end
  turn_gain: 1.2            # [1/s] w = turn_gain * bearing error
  w_max: 0.6                # [rad/s]
  slow_distance: 0.8        # [m] closer to the end, the speed falls in proportion
  position_tolerance: 0.25  # [m] the leg ends this close (by odometry) ...
  heading_tolerance: 0.1    # [rad] ... and turns in place to the waypoint's heading within this; then OBJECT_RECOGNITION, SEARCH
  max_time: 240.0           # [s] on one leg without seeing the poster fails
passage:                    # doors narrower than the envelope avoidance passes: through their centre line
  enabled: true
  min_width: 0.7            # [m] between the edges (two obstacles' ends): narrower is no way through
  max_width: 1.0            # [m] wider, the envelope avoidance passes it (2 d0)
  look_ahead: 3.0           # [m] a passage this far along the way ahead is taken
  station: 0.1              # [m] between the stations along the way where its free width is measured
  lead: 0.6                 # [m] pursuit point on the centre line ahead of the robot's projection
  speed: 0.2                # [m/s] through it
  turn_gain: 1.5            # [1/s]
  w_max: 0.8                # [rad/s]
  beyond: 0.5               # [m] past its line, done
  clearance: 0.05           # [m] beyond robot_radius: its roll-out checked against the laser's points (no avoidance starts while clear)
route:
  switch_distance: 0.6      # [m] a pass waypoint hands over to the next this close (estimated); a waypoint's own switch_distance wins
max_avoidance_time: 90.0    # [s] one avoidance longer fails
max_avoidances: 20          # [-] more fails
max_mission_time: 900.0     # [s]
timeouts:                   # older inputs are missing: stop, say which
  odometry: 0.5             # [s]
  laser: 0.3                # [s] (3 scans at 10 Hz)
  camera: 0.3               # [s] (9 frames at 30 Hz): the robot is told to stop within 0.35 s of a silent camera
max_missing_time: 20.0      # [s] missing longer fails
obstacle_memory: 60.0       # [s] laser points remembered (emergency stop, prediction) behind the laser's view
memory_cell: 0.05           # [m] remembered points thinned to one per cell
recovery_turn: 0.5          # [rad/s] on an emergency stop, at least this turn in place away from the nearest point
