// The behaviour state machine of thesis Fig. 3.5 (§3.5.3) and the motion generation of
// §3.5.4, as one ROS-free object: inputs are stamped observations (odometry, the tracked or
// estimated target, the laser's obstacle models), the output is the command and everything
// that explains it. The Navigator nodelet only converts messages.
//
//   OBJECT_RECOGNITION ──poster recognised──▶ GOAL_DRIVEN ──at the goal, the image agrees──▶ GOAL_REACHED
//        ▲    │ not recognised                 │   ▲  collision predicted (always running)
//        │    ▼                                ▼   │ escape, target tracked
//        │  SEARCH (bounded) ◀──lost── COLLISION_AVOIDANCE (estimated target, virtual line)
//        │                                     │ escape, target out of view
//        └──── heading aligned ──── TARGET_REACQUISITION ◀┘ (only while the estimate is plausible)
//   any bound exceeded ──▶ FAILED (stopped, with the reason)
// A route's waypoint whose poster cannot be seen yet starts in ODOMETRIC_LEG (ours): driving
// on odometry towards where the route puts it, with the avoidance, the detector running; the
// poster detected ──▶ GOAL_DRIVEN; the leg's end reached unseen ──▶ OBJECT_RECOGNITION there
// (then SEARCH, bounded). An avoidance begun on the leg ends back on it.
// The navigator asks for detection (request_detection) whenever it looks for the poster:
// OBJECT_RECOGNITION, TARGET_REACQUISITION, SEARCH, and at the goal until the image confirms it.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vs_nav_common/stamped_buffer.h"
#include "vs_nav_common/unicycle.h"
#include "vs_nav_control/avoidance_supervisor.h"
#include "vs_nav_control/laser_memory.h"
#include "vs_nav_control/odometric_leg.h"
#include "vs_nav_control/odometry_continuity.h"
#include "vs_nav_control/passage.h"
#include "vs_nav_control/positioning.h"
#include "vs_nav_control/safety.h"
#include "vs_nav_control/search.h"
#include "vs_nav_control/visual_prediction.h"
#include "vs_nav_control/visual_servo.h"

namespace vs_nav_control {

enum class Behaviour {
  kObjectRecognition = 0,
  kGoalDriven = 1,
  kCollisionAvoidance = 2,
  kTargetReacquisition = 3,
  kSearch = 4,
  kGoalReached = 5,
  kFailed = 6,
  kOdometricLeg = 7
};
const char* toString(Behaviour b);

/// The target's state as the tracker reports it (vs_nav_msgs/Target).
enum class TargetState { kTracking = 0, kEstimated = 1, kLost = 2, kBehindCamera = 3 };

struct TargetObservation {
  double stamp = 0.0;                 ///< s, the image's
  TargetState status = TargetState::kLost;
  std::vector<Vec2> corners;          ///< normalized, TL TR BR BL; empty when LOST / BEHIND_CAMERA
  Mat3 H_N = Mat3::Identity();        ///< reference -> current, normalized
  std::optional<Plane> plane;         ///< the poster's plane in the camera frame, when known
  double bearing_sigma = -1.0;        ///< rad, 1-sigma of an estimate's bearing (ESTIMATED, BEHIND_CAMERA); -1 unknown
  double last_detection = -1.0;       ///< s, stamp of the frame of the newest detection (found or not); -1 none
};

struct OdometrySample {
  double stamp = 0.0;
  Pose2D pose;           ///< base_link in odom
  double v = 0.0, w = 0.0;
};

/// One scan's obstacles in base_link at the scan's stamp.
struct ObstacleObservation {
  double stamp = 0.0;
  Vec2 sensor_origin = Vec2::Zero();  ///< base_link: where the laser's rays start
  std::vector<ObstacleModel> obstacles;
};

struct NavigatorParams {
  CameraMount mount;
  ServoParams servo;
  PositioningScheme positioning = PositioningScheme::kAxis;
  PositioningParams positioning_params;
  SupervisorParams avoidance;
  SafetyParams safety;
  double positioning_distance = 2.0;  ///< m: positioning takes over from IBVS this close to the goal (pose known)
  /// s of the positioning manoeuvre rolled out against the laser's points before it takes
  /// over: it takes over only when that roll-out is collision-free (the four steps' sideways
  /// legs next to an obstacle otherwise start an avoidance, the avoidance ends, positioning
  /// starts again, ...); IBVS goes on meanwhile. 0: no check
  double positioning_check_time = 60.0;
  double positioning_force_distance = 0.5;  ///< m: this close, positioning takes over even when its roll-out is not clear
  double half_fov = 0.523;            ///< rad: the camera's horizontal half angle of view (atan(cx / fx))
  double view_margin = 0.05;          ///< rad the poster is kept inside the view while positioning
  double feature_tolerance = 0.005;   ///< normalized: goal reached by IBVS alone (positioning: none)
  /// normalized |s - s*| (the feature error): a positioning that ends at the goal by its
  /// pose ends in GOAL_REACHED only when the tracked corners are this close to the
  /// reference's; farther, the ending is refused and the positioning goes on from the image
  double reached_feature_tolerance = 0.05;
  double reached_wait = 3.0;          ///< s at the goal by the pose waiting for the poster to be tracked; then OBJECT_RECOGNITION
  double reached_settle = 0.2;        ///< s after the stop at the goal before an image counts as taken still (and may confirm)
  int reached_max_refusals = 3;       ///< endings the image refused; one more: FAILED
  double lambda_h = 0.8;              ///< 1/s: re-acquisition gain (3.27)
  double thr_hc = 0.05;               ///< normalized: re-acquisition ends when |x_mc| < thr_HC
  double recognition_timeout = 10.0;  ///< s in OBJECT_RECOGNITION before searching
  double estimation_grace = 1.0;      ///< s the goal-driven behaviour continues on an estimated target
  double positioning_blind_time = 30.0;  ///< s positioning may go on with the poster out of view, on odometry
  double reacquisition_timeout = 20.0;///< s
  double reacquisition_max_sigma = 0.35;  ///< rad: re-acquisition turns towards an estimate only while its bearing's sigma is below; else SEARCH
  SearchParams search;
  OdometricLegParams leg;             ///< a route's odometric leg
  PassageParams passage;              ///< doors: through their centre line instead of round an edge
  double max_avoidance_time = 90.0;   ///< s for one avoidance
  int max_avoidances = 20;            ///< avoidances in a mission
  double max_mission_time = 900.0;    ///< s
  double odom_timeout = 0.5;          ///< s: older odometry is missing
  double laser_timeout = 0.3;         ///< s: older obstacles are missing (3 scans at 10 Hz)
  double camera_timeout = 0.3;        ///< s: an older target is missing (9 frames at 30 Hz)
  double max_missing_time = 20.0;     ///< s an input may stay missing before the mission fails
  double obstacle_memory = 60.0;      ///< s laser points are remembered (odom): the emergency stop and the prediction behind the laser's view
  double memory_cell = 0.05;          ///< m: remembered points are thinned to one per cell
  double recovery_turn = 0.5;         ///< rad/s: on an emergency stop, at least this turn in place away from the nearest point
};

std::string validate(const NavigatorParams& p);

struct Transition {
  double stamp = 0.0;
  Behaviour from = Behaviour::kObjectRecognition, to = Behaviour::kObjectRecognition;
  std::string cause;
};

struct NavigatorOutput {
  double stamp = 0.0;
  Command command;                    ///< what to send (limited, finite)
  Behaviour behaviour = Behaviour::kObjectRecognition;
  std::optional<Transition> transition;  ///< when the behaviour changed this cycle
  std::string controller = "none";    ///< the active controller
  std::string missing;                ///< inputs missing or stale ("odometry", "laser", "camera"), comma-separated
  std::string rejected;               ///< the last input refused and why
  std::string notice;                 ///< an input fault handled since the last cycle (an odometry reset bridged), for the log
  std::string failure;                ///< FAILED: the reason
  bool emergency_stop = false;
  Command go, co;                     ///< goal-driven and avoidance commands
  double lambda = 0.0;
  bool avoidance_active = false, escape = false, clockwise = false, virtual_used = false;
  int avoidance_obstacle = -1;        ///< the obstacle avoided (identity across episodes), -1 none
  int avoidance_episodes = 0;         ///< episodes on it so far
  bool end_blocked = false;           ///< the escape holds but the approach would meet the obstacle being passed
  bool model_free = false;            ///< inside the concave part of the obstacle: a model-free step towards its opening
  std::string model_free_cause;       ///< the cycle model-free steps began: why
  double w_virtual = 0.0;
  EnvelopeErrors errors;
  double feature_error = -1.0;        ///< |s - s*| (normalized), -1: no features
  double image_scale = -1.0;          ///< tracked: the poster's image size over the reference's (linear, √ of the areas), -1: not tracked
  bool request_detection = false;     ///< the navigator is looking for the poster: the detector should run on every frame
  std::string goal_check;             ///< at the goal by the pose: why the image did not confirm it (last time)
  std::optional<Pose2D> goal_pose;    ///< the robot in the goal frame (homography + plane)
  int positioning_step = -1;
  bool positioning_blocked = false;   ///< within positioning_distance, but the manoeuvre's roll-out is not clear: IBVS goes on
  bool collision_predicted = false;
  double collision_time = -1.0;
  std::vector<Pose2D> predicted;      ///< the goal-driven roll-out, odom
  std::optional<ObstacleModel> followed;  ///< the obstacle avoided, odom
  std::optional<Vec2> target_point;   ///< where the poster is believed to be, odom
  std::optional<Pose2D> leg_end;      ///< a route's odometric leg: where it ends (the waypoint by odometry), odom
  std::optional<Passage> passage;     ///< the passage (door) being driven through, odom
  Pose2D robot;                       ///< odom
};

class Navigator {
 public:
  /// Throws std::invalid_argument naming every bad parameter.
  explicit Navigator(const NavigatorParams& p);

  /// Inputs; each returns "" or why it was refused (non-finite values, wrong sizes, time
  /// going backwards, no odometry at an obstacle scan's stamp). A refused input is dropped.
  std::string onOdometry(const OdometrySample& s);
  std::string onTarget(const TargetObservation& t);
  std::string onObstacles(const ObstacleObservation& o);

  /// One control cycle at `now` (s, the inputs' clock).
  NavigatorOutput update(double now);

  /// The camera's horizontal half angle of view (from its calibration); false if not in (0, π/2).
  bool setHalfFov(double rad);

  /// A route's waypoint known by odometry: this goal begins on the odometric leg towards
  /// `from_robot`, a pose in the robot's frame where it is at the next update (the first
  /// waypoint: from the route's start).
  void startLeg(const Pose2D& from_robot);
  /// The hand-over to a route's next waypoint: a navigator for `p` that keeps this one's
  /// odometry, obstacles, laser memory, camera freshness and last command (the robot may be
  /// moving: a pass waypoint is left without stopping). `from_previous`: the next waypoint in
  /// this goal's frame — where vision last put this goal, else where the robot is — so the
  /// new one begins on the leg towards it; none: OBJECT_RECOGNITION where the robot is.
  std::unique_ptr<Navigator> handOver(const NavigatorParams& p, const std::optional<Pose2D>& from_previous) const;
  /// The goal in odom, where vision last put it (none before it was seen with a plane).
  const std::optional<Pose2D>& goalInOdom() const { return goal_odom_; }
  /// The poster is tracked (not estimated, not lost).
  bool tracking() const { return visible(); }

  Behaviour behaviour() const { return behaviour_; }
  const std::vector<Transition>& transitions() const { return transitions_; }
  /// positioning endings the image refused (the pose said "at the goal", the image did not)
  int goalRefusals() const { return reached_refusals_; }
  /// avoidance episodes in the mission, and the most any one obstacle needed
  int avoidanceEpisodes() const { return supervisor_.episodes(); }
  int maxEpisodesOnOneObstacle() const { return supervisor_.maxEpisodesOnOneObstacle(); }
  const NavigatorParams& params() const { return p_; }

 private:
  // ---- navigator.cpp: inputs, transitions, the cycle
  std::optional<Pose2D> poseAt(double stamp) const;
  /// The inputs missing or stale at `now`, comma-separated ("" none).
  std::string missingInputs(double now) const;
  /// The target's image placed from where the robot was when it was taken: s* (from the
  /// first tracked image), the poster's point, the view anchor, the goal pose.
  void locateTarget(const Pose2D& robot, bool camera_fresh, NavigatorOutput& out);
  void transition(double now, Behaviour to, const std::string& cause, NavigatorOutput& out);
  /// Whatever the behaviour: the emergency stop on the remembered points (and its turn
  /// away from them), then the limits.
  Command safeCommand(Command cmd, const Pose2D& robot, double dt, NavigatorOutput& out);
  bool haveCorners() const;
  bool visible() const;

  // ---- one step per behaviour, dispatched by update: this cycle's command, after any
  // transition it made (GOAL_DRIVEN, COLLISION_AVOIDANCE: navigator_goal_driven.cpp; the
  // others: navigator_looking.cpp)
  Command stepObjectRecognition(double now, NavigatorOutput& out);
  Command stepGoalDriven(double now, const Pose2D& robot, double dt, NavigatorOutput& out);
  Command stepAvoidance(double now, const Pose2D& robot, double dt, NavigatorOutput& out);
  Command stepTargetReacquisition(double now, const Pose2D& robot, NavigatorOutput& out);
  Command stepSearch(double now, const Pose2D& robot, NavigatorOutput& out);
  /// navigator_leg.cpp
  Command stepOdometricLeg(double now, const Pose2D& robot, double dt, NavigatorOutput& out);

  // ---- navigator_goal_driven.cpp: the motion generation of GOAL_DRIVEN and COLLISION_AVOIDANCE
  /// The goal-driven command and what predicts it at other poses (the supervisor's roll-outs).
  struct GoalMotion {
    Command go;
    GoalPredictor predict;
    bool on_target = false;  ///< from the poster (servo or positioning), not the virtual line
  };
  /// Both behaviours alike (§3.5.4): the goal-driven motion, blended with the avoidance by the
  /// supervisor, which also starts and ends the avoidance.
  Command driveToGoal(double now, const Pose2D& robot, double dt, bool avoiding, NavigatorOutput& out);
  /// Positioning takes over from IBVS close to the goal, once its manoeuvre is clear.
  void takeOverPositioning(double now, const Pose2D& robot, NavigatorOutput& out);
  /// The positioning manoeuvre from the robot (odom) with its pose `goal_pose` in the goal
  /// frame, rolled out positioning_check_time s: clear of the remembered laser points?
  bool positioningClear(const Pose2D& robot, const Pose2D& goal_pose) const;
  /// The goal-driven motion now: on the poster (the servo, or the positioning), else the
  /// virtual line; nothing: the cycle ended in a transition (at the goal, positioning failed).
  std::optional<GoalMotion> goalMotion(double now, const Pose2D& robot, bool avoiding, NavigatorOutput& out);
  /// The positioning's command; nothing: the cycle ended (at the goal, or failed).
  std::optional<Command> positioningCommand(double now, bool avoiding, NavigatorOutput& out);
  /// navigator_passage.cpp: a passage (door) the way ahead crosses replaces the goal-driven
  /// motion by its centre line until the robot is through (not while avoiding or positioning).
  void throughPassage(const Pose2D& robot, bool avoiding, GoalMotion& m, NavigatorOutput& out);
  /// The passage's roll-out from `robot`, through it and beyond, clear of the latest scan's
  /// points by passage/clearance (the emergency stop still watches the remembered ones).
  bool passageClear(const Pose2D& robot) const;
  /// The poster out of view: what follows the avoidance is predicted instead.
  void predictOutOfView(const Pose2D& robot, bool avoiding, GoalMotion& m) const;
  /// The avoidance supervisor on this cycle's obstacles and the remembered points.
  Command supervise(double now, const Pose2D& robot, double dt, const GoalMotion& m, NavigatorOutput& out);
  /// The goal-driven command for the robot `delta` (in the current base frame) away from
  /// where it is now; positioning: the controller `pc`.
  Command goalCommand(const Pose2D& delta, PositioningController* pc, double* feature_error) const;
  VisualState visualState(const Pose2D& delta) const { return visualStateFrom(*target_, delta); }
  /// The corners of `t` seen from the robot `delta` (in the base frame of `t`'s robot) away.
  VisualState visualStateFrom(const TargetObservation& t, const Pose2D& delta) const {
    return visual_prediction_.predict(t.corners, t.H_N, t.plane, delta);
  }
  /// The goal-driven motion at pose `q` (odom) with the poster out of view: the
  /// re-acquisition turn (3.27) until the poster is centred, then the servo — as the
  /// behaviours that follow an avoidance will move. From the last corners known (anchor_).
  Command approachCommand(const Pose2D& q) const;

  // ---- navigator_goal_check.cpp: GOAL_REACHED by the image
  /// The feature error of the tracked poster (nothing unless TRACKING).
  std::optional<double> imageError() const;
  /// The positioning says "at the goal": GOAL_REACHED when the image agrees; else a refusal
  /// (the positioning restarts from the image: false, the cycle goes on) or, with the poster
  /// not tracked, standing still to look (true: the cycle ends here, as after a transition).
  bool confirmGoal(double now, const std::string& pose_text, NavigatorOutput& out);

  // ---- navigator_looking.cpp: where the poster is believed to be, and turning to it
  void rememberTarget(const Pose2D& robot);
  double targetBearing(const Pose2D& robot) const;
  Command reacquisition(const Pose2D& robot, double* error) const;
  /// The estimate is worth turning to: its bearing's sigma is unknown or below reacquisition_max_sigma.
  bool estimatePlausible() const;
  std::string doubtText() const;

  NavigatorParams p_;
  Behaviour behaviour_ = Behaviour::kObjectRecognition;
  double entered_ = 0.0;              ///< when the behaviour began
  double started_ = -1.0;             ///< first update
  std::vector<Transition> transitions_;

  /// the odometry of the last 5 s (a sample on the newest's stamp is taken after it)
  vs_nav_common::StampedBuffer<OdometrySample> odom_{10000, 5.0};
  std::optional<TargetObservation> target_;
  double target_received_ = -1e9;
  double obstacles_stamp_ = -1e9;
  std::vector<ObstacleModel> obstacles_;  ///< odom
  OdometryContinuity continuity_;          ///< an odometry reset bridged (the odom-frame state kept)
  std::string notice_;                     ///< for the next output's notice
  vs_nav_obstacles::Points scan_points_;   ///< odom: all of the latest scan's obstacle points
  LaserMemory memory_;
  double missing_since_ = -1.0;
  std::string rejected_;

  std::unique_ptr<GoalDrivenController> servo_;
  VisualPrediction visual_prediction_;
  PositioningController positioning_;
  bool positioning_active_ = false;
  double positioning_checked_ = -1e9;  ///< when the positioning roll-out was last checked
  AvoidanceSupervisor supervisor_;
  double last_seen_ = -1e9;          ///< last TRACKING target
  std::optional<Vec3> target_point_;  ///< poster centroid, odom (z: height)
  struct ViewAnchor {
    Pose2D robot;                     ///< odom, when the corners were known
    TargetObservation target;         ///< with corners (tracked or estimated)
  };
  std::optional<ViewAnchor> anchor_;  ///< the newest corners known and where from
  std::optional<Pose2D> goal_pose_;   ///< this cycle's robot pose in the goal frame
  std::optional<Pose2D> goal_odom_;   ///< the goal in odom, where vision last put it

  Command last_command_;
  double recovery_side_ = 0.0;  ///< the emergency stop's turn (+1 left, -1 right) while it lasts; 0: none
  double last_update_ = -1.0;
  Search search_;
  // a route's odometric leg
  std::optional<Pose2D> leg_;          ///< its end, odom; cleared once the poster is tracked
  std::optional<Pose2D> leg_pending_;  ///< startLeg's, in the robot's frame: placed at the next update
  bool leg_arrived_ = false;           ///< at its end by position: turning to its heading
  double leg_started_ = -1.0;          ///< s, -1: when the first update runs
  std::optional<Passage> passage_;     ///< the passage being driven through
  double passage_searched_ = -1e9;     ///< the scan's stamp findPassage last found none in
  // goal confirmation
  double reached_waiting_since_ = -1.0;
  double stopped_at_ = -1.0;  ///< when the positioning last said "at the goal" (the stop); -1: it does not
  int reached_refusals_ = 0;
  std::string failure_;
};

}  // namespace vs_nav_control
