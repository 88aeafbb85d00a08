// The robot-camera system of thesis §3.3: a unicycle (2.9) with a fixed forward camera,
// and the Jacobian (3.1)-(3.2) from the robot's (v, w) to the camera's kinematic screw.
// No ROS.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "vs_nav_control/types.h"

namespace vs_nav_control {

/// The camera's optical centre in base_link: t_x ahead of the wheel axis, t_y to the left,
/// at `height`; optical axis along the robot's x (zero pitch, roll and yaw).
struct CameraMount {
  double t_x = 0.0;     ///< m
  double t_y = 0.0;     ///< m
  double height = 0.9;  ///< m
};

/// (3.2): v_c = J [v w]ᵀ with J = [0 0 1 0 0 0; -t_x 0 -t_y 0 -1 0]ᵀ, the camera screw in
/// the optical frame (z forward, x right, y down).
Eigen::Matrix<double, 6, 2> robotJacobian(const CameraMount& m);

/// The mounting from the optical frame's pose in base_link (tf: rotation `R`, translation
/// `t`): the optical axis must look straight ahead and level, the image's x to the right
/// (the model of (3.2)), within `max_angle` rad; else nullopt and `why` says by how much.
std::optional<CameraMount> cameraMountFromPose(const Mat3& R, const Vec3& t, double max_angle, std::string* why);

/// The optical frame's pose in the world for a robot at `robot` (world z up).
Eigen::Isometry3d cameraPose(const Pose2D& robot, const CameraMount& m);

/// Normalized projection of a world point by the camera of a robot at `robot`; false if
/// the point is not in front (depth <= 1e-6). `depth` receives Z.
bool projectPoint(const Pose2D& robot, const CameraMount& m, const Vec3& p_world, Vec2& x, double* depth = nullptr);

}  // namespace vs_nav_control
