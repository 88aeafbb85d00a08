// The algebra of planar poses (SE(2)), written once for the obstacle and control cores. No ROS.
#pragma once

#include <cmath>

#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

/// a ∘ b: the pose b, given in a's frame, in a's parent frame.
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return Pose2D{a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.theta + b.theta)};
}

/// a⁻¹.
inline Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return Pose2D{-c * a.x - s * a.y, s * a.x - c * a.y, wrapAngle(-a.theta)};
}

/// a⁻¹ ∘ b: the pose b in a's frame.
inline Pose2D between(const Pose2D& a, const Pose2D& b) { return compose(inverse(a), b); }

/// T p: the point p, given in T's frame, in T's parent frame.
inline Vec2 transformPoint(const Pose2D& T, const Vec2& p) {
  const double c = std::cos(T.theta), s = std::sin(T.theta);
  return Vec2(T.x + c * p.x() - s * p.y(), T.y + s * p.x() + c * p.y());
}

/// The pose a fraction s in [0, 1] of the way from a to b (positions linearly, the heading on the short way).
inline Pose2D interpolate(const Pose2D& a, const Pose2D& b, double s) {
  return Pose2D{a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), wrapAngle(a.theta + s * wrapAngle(b.theta - a.theta))};
}

}  // namespace vs_nav_obstacles
