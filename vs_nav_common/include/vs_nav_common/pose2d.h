// The planar pose and its algebra (SE(2)), written once for every core: the simulator's, the
// obstacle pipeline's, the navigator's. Header-only, ROS-free (Eigen for points).
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace vs_nav_common {

/// A planar pose: position in metres, heading in radians (REP 103: x forward, y left).
struct Pose2D {
  double x = 0.0, y = 0.0, theta = 0.0;
};

/// An angle wrapped to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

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
inline Eigen::Vector2d transformPoint(const Pose2D& T, const Eigen::Vector2d& p) {
  const double c = std::cos(T.theta), s = std::sin(T.theta);
  return Eigen::Vector2d(T.x + c * p.x() - s * p.y(), T.y + s * p.x() + c * p.y());
}

/// The pose a fraction s in [0, 1] of the way from a to b (positions linearly, the heading on the short way).
inline Pose2D interpolate(const Pose2D& a, const Pose2D& b, double s) {
  return Pose2D{a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), wrapAngle(a.theta + s * wrapAngle(b.theta - a.theta))};
}

}  // namespace vs_nav_common
