// Plain types shared by the simulator core. No ROS.
#pragma once

#include <cmath>
#include <string>

#include "vs_nav_common/pose2d.h"

namespace vs_nav_sim {

/// A planar pose: position in metres, heading in radians (REP 103: x forward, y left);
/// vs_nav_common/pose2d.h, the one every core uses.
using vs_nav_common::Pose2D;

/// An RGB colour, each channel in [0, 1].
struct Color {
  double r = 0.7;
  double g = 0.7;
  double b = 0.7;
};

/// Wraps an angle to (-pi, pi].
using vs_nav_common::wrapAngle;

inline double deg2rad(double d) { return d * M_PI / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / M_PI; }

using vs_nav_common::compose;
using vs_nav_common::inverse;

}  // namespace vs_nav_sim
