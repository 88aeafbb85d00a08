// Pinhole cameras on the robot: intrinsics, horizontal mounting, projection. No ROS.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vs_nav_sim/types.h"

namespace vs_nav_sim {

/// Pinhole intrinsics in the ROS / OpenCV convention: pixel (0,0) is the *centre* of the
/// top-left pixel, u to the right, v down.
struct PinholeIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 554.0, fy = 554.0;  ///< px
  double cx = 319.5, cy = 239.5;  ///< px
};

/// A sensor fixed on the robot: position in base_link (m) and yaw about z (rad). Cameras
/// look horizontally (zero pitch and roll).
struct Mount {
  double x = 0.0, y = 0.0, z = 0.9;
  double yaw = 0.0;
};

/// base_link -> sensor body frame (x forward, y left, z up).
Eigen::Isometry3d mountTransform(const Mount& m);

/// Rotation from a body frame (x fwd, y left, z up) to its optical frame (z fwd, x right,
/// y down), as REP 103 prescribes for cameras: T_body_optical.
Eigen::Isometry3d bodyToOptical();

/// World (map) pose of a camera's optical frame for a robot at `robot`.
Eigen::Isometry3d opticalInWorld(const Pose2D& robot, const Mount& m);

/// Projects a world point through a camera whose optical frame is `T_world_optical`.
/// Returns nothing if the point is not in front of the camera (z <= 1e-9).
std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& K, const Eigen::Isometry3d& T_world_optical,
                                       const Eigen::Vector3d& p_world);

/// Checks intrinsics; returns an error message, or "" when valid.
std::string validate(const PinholeIntrinsics& K);

}  // namespace vs_nav_sim
