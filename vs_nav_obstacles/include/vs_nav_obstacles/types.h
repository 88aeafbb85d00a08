// Plain types of the obstacle core. No ROS.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace vs_nav_obstacles {

using Vec2 = Eigen::Vector2d;
using Points = std::vector<Vec2, Eigen::aligned_allocator<Vec2>>;

/// Planar pose (m, m, rad), REP 103.
struct Pose2D {
  double x = 0.0, y = 0.0, theta = 0.0;
};

inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

/// z-component of the cross product (b - a) x (c - a): twice the signed area of the
/// triangle a, b, c — thesis (2.4). Positive when a, b, c turn counter-clockwise.
inline double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
}

}  // namespace vs_nav_obstacles
