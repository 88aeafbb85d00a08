// Pinhole cameras on the robot: intrinsics, horizontal mounting, projection. No ROS.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vs_nav_common/pinhole.h"
#include "vs_nav_sim/types.h"

namespace vs_nav_sim {

/// Pinhole intrinsics in the ROS / OpenCV convention (vs_nav_common/pinhole.h).
using vs_nav_common::PinholeIntrinsics;

/// The simulated camera unless configured: 640x480, 554 px focal length (60° across).
inline PinholeIntrinsics simulatedCamera() { return PinholeIntrinsics{554.0, 554.0, 319.5, 239.5, 640, 480}; }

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

/// `validate`'s reasons, and an image size the renderer can take (16..8192 px).
std::string validateForRendering(const PinholeIntrinsics& K);

}  // namespace vs_nav_sim
