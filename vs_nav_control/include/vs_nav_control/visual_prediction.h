// The visual state predicted while the poster cannot be tracked (thesis §3.5.5.2, the
// virtual target): the corners last known, seen from where the robot's odometry says the
// camera has moved since, with the homography recovered from the remembered plane (3.31).
// The servo and the roll-outs go on on it. No ROS.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "vs_nav_control/robot_model.h"
#include "vs_nav_control/visual_servo.h"

namespace vs_nav_control {

class VisualPrediction {
 public:
  /// `z_bar`: m, the depth assumed for corners without a plane (or not in front on it).
  VisualPrediction(const CameraMount& mount, double z_bar);

  /// The features of the corners `x` (normalized; the homography H_N, reference -> then,
  /// and the plane then, when known) seen from the robot moved by `delta` (in its base
  /// frame then). No corners when one falls behind the predicted camera; depths and plane
  /// only with a plane.
  VisualState predict(const std::vector<Vec2>& x, const Mat3& H_N, const std::optional<Plane>& plane,
                      const Pose2D& delta) const;

 private:
  Eigen::Isometry3d T_base_cam_;
  double z_bar_;
};

}  // namespace vs_nav_control
