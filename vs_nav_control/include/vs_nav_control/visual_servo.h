// Goal-driven controllers (thesis §3.4): IBVS on the poster's four corners — IJP, IJPU,
// IJC, IJCU (3.12)-(3.18) — with a constant or profiled linear velocity, the PBVS heading
// controller (3.21), and 2½-D visual servoing (3.22)-(3.26) reduced to the unicycle. No ROS.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vs_nav_control/robot_model.h"
#include "vs_nav_control/types.h"

namespace vs_nav_control {

enum class GoalLaw { kIJP, kIJPU, kIJC, kIJCU, kPBVS, kHVS };
GoalLaw parseGoalLaw(const std::string& s, bool* ok = nullptr);
const char* toString(GoalLaw l);

/// What the goal-driven controllers see: the current corners (normalized), their depths
/// when known, and the homography from the reference (desired) image.
struct VisualState {
  std::vector<Vec2> x;          ///< current normalized corners
  std::vector<double> Z;        ///< their depths (m), empty if unknown
  Mat3 H_N = Mat3::Identity();  ///< reference -> current, normalized
  std::optional<Plane> plane;   ///< the poster's plane in the current camera frame
};

/// (3.10): the interaction matrix of a normalized point (x, y) at depth Z, for the camera
/// screw (v, ω) in the optical frame — the same as ViSP's vpFeaturePoint::interaction().
Eigen::Matrix<double, 2, 6> pointInteraction(double x, double y, double Z);

/// Depths of normalized points on a plane: Z_i = d / (nᵀ [x_i y_i 1]).
std::vector<double> depthsOnPlane(const std::vector<Vec2>& x, const Plane& p);

struct ServoParams {
  GoalLaw law = GoalLaw::kIJP;
  double lambda = 0.6;      ///< 1/s, feature-error gain of (3.12) / heading gain of (3.21)
  double v_max = 0.3;       ///< m/s
  bool profiled = true;     ///< v = v_max tanh(|e| / e_ref) (true) or v = v_max (false)
  double e_ref = 0.15;      ///< normalized-image units at which the profile reaches 76 % of v_max
  double z_bar = 2.0;       ///< m, the uniform depth of IJPU / IJCU (3.14)
  double w_max = 1.0;       ///< rad/s
};

std::string validate(const ServoParams& p);

/// The desired features s*: the reference image's corners, normalized, with their depths
/// Z* at the goal (needed by 2½-D; the others work without).
struct DesiredFeatures {
  std::vector<Vec2> x;
  std::vector<double> Z;
};

class GoalDrivenController {
 public:
  GoalDrivenController(const DesiredFeatures& desired, const CameraMount& mount, const ServoParams& params);

  /// (v, w) for the current visual state; nothing when the state does not allow the law
  /// (PBVS / 2½-D without a usable homography, IJP without depths falls back to z_bar).
  Command compute(const VisualState& s) const;

  /// |s - s*| of the points (normalized units): the convergence measure.
  double error(const VisualState& s) const;

  const ServoParams& params() const { return params_; }
  const DesiredFeatures& desired() const { return desired_; }
  /// The poster's size in the image with these corners over its size at the goal (linear:
  /// the square root of the areas' ratio); 0 when either has no area.
  double imageScale(const std::vector<Vec2>& corners) const;

  /// (3.12) for given stacked features, errors and interaction matrices (exposed for tests).
  static double omegaFor(const Eigen::VectorXd& e, const Eigen::VectorXd& L_v, const Eigen::VectorXd& L_w, double v,
                         double lambda);

 private:
  double linearVelocity(double e) const;
  /// +1 forward, -1 backward (the poster looks larger than at the goal)
  double direction(const VisualState& s) const;
  Command ibvs(const VisualState& s, bool centroid, bool uniform) const;
  Command pbvs(const VisualState& s) const;
  Command hvs(const VisualState& s) const;

  DesiredFeatures desired_;
  CameraMount mount_;
  ServoParams params_;
  Eigen::Matrix<double, 6, 2> J_;
};

/// The rotation and the translation direction between the desired camera and the current one
/// from the normalized homography, picking the decomposition whose plane faces the camera,
/// is vertical and agrees with `plane` (current frame) when given. R maps desired-frame
/// vectors to current-frame ones; t_over_d is the translation over the desired camera's
/// distance to the plane.
struct HomographyMotion {
  Mat3 R;
  Vec3 t_over_d;
  Vec3 n_desired;
};
std::optional<HomographyMotion> motionFromHomography(const Mat3& H_N, const std::optional<Plane>& plane);

}  // namespace vs_nav_control
