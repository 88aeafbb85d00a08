// Ending *at* the goal pose: IBVS alone cannot steer a unicycle onto a pose, so the
// goal-driven behaviour finishes with a positioning scheme on the relative pose that the
// homography and the poster's plane give. Two schemes, a parameter:
//  - `axis` (default): the goal's optical axis (the line y = 0 of the goal frame) followed
//    by line-of-sight guidance whose heading is bounded so that the poster stays in view,
//    the remaining distance as the speed, a final rotation in place; backing up and trying
//    again when the robot arrives a little beside the goal, the four steps below (blind, on
//    odometry, while the turns take the poster out of view) when it arrives far beside it.
//  - `four_step`: the four-step switching of §3.6.4.5 (turn to face the axis, drive onto
//    it, turn along it, drive along it with (2.11)). Its ±90° turns take a perspective
//    camera's poster out of view (the estimator bridges that); it is the scheme the
//    spherical camera of §3.6 makes natural.
//  - `spherical`: the same four steps as §3.6.4.5 writes them, on spherical features
//    (vs_nav_control/spherical.h): symmetric virtual points on a plane ahead of the goal,
//    seen from the current pose estimate by a virtual spherical camera over the wheel axis;
//    steps 2 and 4 servo their (θ, φ), which exist all round the robot — behind the image
//    plane included.
// No ROS.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vs_nav_control/robot_model.h"
#include "vs_nav_control/spherical.h"
#include "vs_nav_control/types.h"
#include "vs_nav_control/visual_servo.h"

namespace vs_nav_control {

/// The current robot pose in the goal's robot frame (x towards the poster, y left), from
/// the normalized homography (reference -> current) and the poster's plane in the current
/// camera frame (which fixes the scale). Nothing when no decomposition is consistent.
std::optional<Pose2D> poseFromHomography(const Mat3& H_N, const Plane& plane_current, const CameraMount& mount);

enum class PositioningScheme { kNone, kAxis, kFourStep, kSpherical };
PositioningScheme parsePositioning(const std::string& s, bool* ok = nullptr);
const char* toString(PositioningScheme s);

struct PositioningParams {
  double k_rho = 0.4;         ///< 1/s: speed = k_rho × remaining distance
  double v_min = 0.03;        ///< m/s: slowest approach speed (no creeping stall)
  double v_max = 0.25;        ///< m/s
  double w_max = 0.6;         ///< rad/s
  // axis
  double lookahead = 0.3;     ///< m: line-of-sight distance along the axis
  double max_heading = 0.8;   ///< rad: bound on the heading off the axis (the view window bounds it further)
  double k_theta = 1.5;       ///< 1/s: heading gain
  double backup_distance = 0.4;  ///< m: how far back (at least) the robot goes to try again
  double max_backup_distance = 0.8;  ///< m: ... and at most (the laser does not see behind)
  int max_backups = 3;
  double max_backup_lateral = 0.1;  ///< m: beside the goal by more, or after max_backups, the four steps instead
  // four-step
  double lambda = 0.8;        ///< 1/s: rotation gain
  double k_line = 2.0;        ///< 1/m: the gain of (2.11) in step 4
  double lateral_tolerance = 0.03;   ///< m: |y| small enough to skip steps 1-2
  double rotation_tolerance = 0.02;  ///< rad: end of a rotation step
  // spherical: the virtual points (their size only scales the features)
  double spherical_distance = 1.5;   ///< m: their plane ahead of the goal
  double spherical_size = 0.3;       ///< m: half width and half height of their square
  // all
  double position_tolerance = 0.01;  ///< m: done
  double heading_tolerance = 0.01;   ///< rad: done
};

std::string validate(const PositioningParams& p);

/// Headings (goal frame, rad) that keep the poster in the camera's view, [min, max].
struct HeadingWindow {
  double min = -M_PI, max = M_PI;
};

/// The heading window from the poster's corners (normalized) seen at heading `theta`: the
/// robot may turn until the poster's outermost corner is `margin` rad inside the view's
/// half angle `half_fov`.
HeadingWindow viewWindow(const std::vector<Vec2>& corners, double theta, double half_fov, double margin);

/// Drives the relative pose to zero. Stateful (the schemes remember their step).
class PositioningController {
 public:
  PositioningController(PositioningScheme scheme, const PositioningParams& params);
  void reset();
  /// The command for the robot at `pose` in the goal frame; `done` when within tolerances.
  Command compute(const Pose2D& pose, bool& done, const HeadingWindow& view = HeadingWindow{});
  /// Kept for callers: the schemes no longer give up (the axis scheme falls back on the
  /// four steps when it arrives beside the goal).
  bool failed() const { return failed_; }
  bool fellBack() const { return fallback_; }
  /// on the goal's abscissa with a lateral error below lateral_tolerance that the manoeuvres
  /// cannot take out further (the four steps skip it; the back-ups are spent): the final
  /// rotation ends the positioning there
  bool settled() const { return settled_; }
  int step() const { return step_; }  ///< four-step: 1..4; axis: 0 approach, 1 backing up, 2 final rotation
  PositioningScheme scheme() const { return scheme_; }
  const PositioningParams& params() const { return p_; }

 private:
  Command axis(const Pose2D& q, const HeadingWindow& view);
  Command fourStep(const Pose2D& q);

  PositioningScheme scheme_;
  PositioningParams p_;
  int step_ = 0;
  int backups_ = 0;
  bool failed_ = false;
  bool fallback_ = false;  ///< axis: the four steps took over
  bool settled_ = false;
  std::vector<Vec3> sphere_goal_;            ///< spherical: the virtual points in the goal's frame
  Eigen::VectorXd sphere_s_star_;
  std::optional<spherical::SwitchingScheme> sphere_;
  double heading1_ = 0.0;  ///< four-step: step 1's heading (±π/2), 0 while undecided
  double backup_x_ = 0.0;
};

}  // namespace vs_nav_control
