// A closed-loop kinematic harness for the navigator, with no ROS and no images: a unicycle
// (2.9) in a world of analytic obstacles that a simulated laser sees through the obstacle
// core (scan -> clusters -> chains -> B-splines), a poster whose corners are projected
// ideally through a pinhole camera, and a target that is TRACKING while fully in view once
// a detection found it: a detection looks at the frame it was asked on and answers
// `detection_delay` later, asked as the tracker asks (every frame while the poster is not
// tracked and its estimate is in view or unknown, every blind_detection_period otherwise)
// and as the navigator asks; the target is ESTIMATED exactly (ideal estimation) or LOST
// when out of view. Used by the tests and by `./vsnav bench control`.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "vs_nav_common/pinhole.h"
#include "vs_nav_control/navigator.h"
#include "vs_nav_control/route_session.h"
#include "vs_nav_obstacles/analytic_scene.h"
#include "vs_nav_obstacles/pipeline.h"

namespace vs_nav_control::harness {

struct Poster {
  Vec3 center{6.44, 0.0, 0.9};  ///< m, world
  double yaw = M_PI;             ///< rad: the direction the poster faces
  double width = 0.558, height = 0.735;  ///< m
  /// TL, TR, BR, BL as seen by a camera facing it.
  std::vector<Vec3> corners() const;
};

/// The harness's camera: the simulator's default (640x480, 554 px), without the simulator.
struct CameraModel : vs_nav_common::PinholeIntrinsics {
  CameraModel() : PinholeIntrinsics{554, 554, 319.5, 239.5, 640, 480} {}
  bool inImage(const Vec2& x_normalized) const { return contains(denormalize(x_normalized)); }
};

/// The obstacle extraction the navigator is meant to run with: knots every 0.3 m along
/// the chains (the obstacle core's default is 0.1 m, for accuracy); the curvature of an
/// interpolating spline through noisy knots grows as noise / spacing², and (2.11) feeds it
/// forward.
inline vs_nav_obstacles::ExtractorParams navigationExtractorParams() {
  vs_nav_obstacles::ExtractorParams e;
  e.knot_spacing = 0.3;
  return e;
}

struct HarnessParams {
  double dt = 0.1;                 ///< s: control, camera and odometry period
  int laser_every = 1;             ///< scans every this many cycles
  double detection_delay = 0.5;    ///< s a detection takes (it finds the poster if it was wholly in view in its frame)
  double image_latency = 0.0;      ///< s from an image's stamp to its target reaching the navigator (render, tracking, transport)
  double blind_detection_period = 1.0;  ///< s between the tracker's requests while its estimate is out of view
  bool ideal_estimation = true;    ///< out of view: ESTIMATED with the true corners (else LOST)
  bool plane_known = true;         ///< the poster's plane is given (else never: IBVS with z_bar only)
  double max_time = 240.0;         ///< s
  vs_nav_obstacles::testing::LaserSpec laser;
  Pose2D laser_in_base{0.2, 0.0, 0.0};
  vs_nav_obstacles::ExtractorParams extractor = navigationExtractorParams();
  CameraModel camera;
  bool keep_trace = false;
  /// the poster is seen only when no obstacle of the scene (all walls, full height) lies
  /// between the camera and each corner: off, a poster shows through walls (one room)
  bool occlusion = false;
};

struct TraceSample {
  double t;
  Pose2D pose;
  Command cmd;
  Behaviour behaviour;
  double lambda;
  bool in_view;
  bool escape;
  double delta_obs, w_go, w_co;
  std::string controller;
  bool emergency_stop;
  double v_go;
};

/// A detection the harness ran: the frame it looked at.
struct DetectionSample {
  double stamp;
  Pose2D pose;
  Behaviour behaviour;
  bool found;
  bool moving;  ///< the robot was moving (turning or driving) when the frame was taken
};

struct RunResult {
  bool reached = false;            ///< GOAL_REACHED and truly within the tolerances below
  Behaviour final_behaviour = Behaviour::kObjectRecognition;
  std::string failure;
  double time = 0.0;               ///< s
  double position_error = 0.0;     ///< m, true, at the end
  double heading_error = 0.0;      ///< rad, true, at the end
  bool collided = false;
  double min_clearance = 1e9;      ///< m between the robot's disc and the obstacles
  double min_center_distance = 1e9;///< m between the robot's centre and the obstacles
  double path_length = 0.0;        ///< m
  double mean_abs_dw = 0.0;        ///< rad/s per cycle
  int w_sign_changes = 0;          ///< of ω beyond ±0.02 rad/s
  int lambda_switches = 0;         ///< λ leaving or returning to 0
  double max_dwdt = 0.0;           ///< rad/s²
  double us_per_cycle = 0.0;       ///< mean wall time of Navigator::update
  double us_per_cycle_max = 0.0;
  int cycles = 0;
  int view_losses = 0;             ///< the poster left the view
  int view_losses_goal_driven = 0; ///< ... while GOAL_DRIVEN with no avoidance so far
  int avoidances = 0;
  int max_episodes_one_obstacle = 0;  ///< the most avoidance episodes one obstacle needed (the navigator's identities)
  int model_free_cycles = 0;       ///< cycles stepping model-free out of a concavity
  int emergency_stops = 0;
  double final_feature_error = -1.0; ///< normalized |s - s*| at the end (-1: no features)
  int goal_refusals = 0;           ///< positioning endings the image refused
  std::vector<Transition> transitions;
  std::vector<DetectionSample> detections;
  std::vector<TraceSample> trace;
};

class Harness {
 public:
  Harness(const vs_nav_obstacles::testing::Scene& scene, const Poster& poster, const Pose2D& goal,
          const CameraMount& mount, double robot_radius, const HarnessParams& params);

  /// The obstacles the laser sees from `robot`, in base_link.
  ObstacleObservation sense(const Pose2D& robot, double stamp);
  /// The target as the tracker would report it from `robot`; `tracking` is the tracker's
  /// state, `last_detection` the frame stamp of its newest detection (-1: none).
  TargetObservation observe(const Pose2D& robot, double stamp, bool tracking, double last_detection = -1.0) const;
  /// All four corners in front of the camera and inside the image (and, with occlusion,
  /// not hidden by the scene).
  bool inView(const Pose2D& robot) const;

  /// After each cycle of a run (`pose`: the true one): the navigator for the next cycle —
  /// the same, or a route's next waypoint's after a hand-over (the tracker then starts
  /// afresh on its poster: setTarget first) — or nullptr to end the run there.
  using CycleHook = std::function<Navigator*(const NavigatorOutput& out, double t, const Pose2D& pose)>;
  /// Runs the navigator from `start` until GOAL_REACHED, FAILED, a collision or max_time
  /// (with a hook: until it returns nullptr, a collision or max_time).
  RunResult run(Navigator& nav, const Pose2D& start, const CycleHook& hook = {});
  /// The poster and the goal pose the camera and the scoring use from now on (a route's next).
  void setTarget(const Poster& poster, const Pose2D& goal);

  const vs_nav_obstacles::testing::Scene& scene() const { return scene_; }

 private:
  vs_nav_obstacles::testing::Scene scene_;
  Poster poster_;
  std::vector<Vec3> corners_;
  Pose2D goal_;
  CameraMount mount_;
  double radius_;
  HarnessParams p_;
  vs_nav_obstacles::ObstacleExtractor extractor_;
  /// the poster was tracked once since setTarget: only then does the (ideal) tracker
  /// estimate it out of view — a route's next poster is unknown until it is detected
  bool target_seen_ = true;
};

/// A route through the harness: a poster and a goal pose per waypoint, driven through a
/// RouteSession with the navigator's hand-over, as the Navigator nodelet drives it.
struct RouteStopTruth {
  Poster poster;
  Pose2D goal;  ///< where its reference was taken
};
struct RouteRunResult {
  RunResult run;                        ///< the whole run (the last navigator's transitions)
  std::size_t reached = 0;              ///< waypoints reached in order (by the session)
  std::vector<double> position_errors;  ///< m, true, at each hand-over (the last: at GOAL_REACHED)
  std::vector<double> heading_errors;   ///< rad, true
  std::vector<Pose2D> handover_poses;   ///< the true poses at the hand-overs
  std::vector<std::vector<Transition>> transitions;  ///< per waypoint
  bool completed = false;               ///< the session said every waypoint reached
  std::string failure;                  ///< the session's, naming the waypoint
};
/// `route[k]` is driven with `truth[k]`'s poster and scored against its goal.
RouteRunResult runRoute(Harness& h, const std::vector<RouteStopTruth>& truth, const std::vector<RouteWaypoint>& route,
                        const RouteParams& rp, const NavigatorParams& p, const Pose2D& start);

/// Prints a run's trace (every `every`-th cycle), each line after `prefix`: for debugging.
void printTrace(const RunResult& r, const char* prefix = "", std::size_t every = 1);

/// Params of the navigator matching the simulator's robot (the defaults, camera at 0.9 m).
NavigatorParams defaultNavigatorParams();

/// The thesis experiment's room: walls at x = -1.5 .. 6.5, y = ±2.5 (the default Poster
/// hangs on its far wall; the goal of the tests is (5, 0, 0)).
vs_nav_obstacles::testing::Scene thesisRoom();

}  // namespace vs_nav_control::harness
