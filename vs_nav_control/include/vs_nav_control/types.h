// Plain types of the control core. No ROS.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "vs_nav_obstacles/types.h"

namespace vs_nav_control {

using vs_nav_obstacles::Pose2D;
using vs_nav_obstacles::Vec2;
using vs_nav_obstacles::wrapAngle;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// A velocity command of the unicycle (2.9): v m/s forward, w rad/s counter-clockwise.
struct Command {
  double v = 0.0;
  double w = 0.0;
  bool finite() const { return std::isfinite(v) && std::isfinite(w); }
};

/// A plane nᵀX = d in a camera frame (n unit, d > 0 in front).
struct Plane {
  Vec3 n = Vec3::UnitZ();
  double d = 1.0;
};

}  // namespace vs_nav_control
