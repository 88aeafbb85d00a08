// Plain types shared by the simulator core. No ROS.
#pragma once

#include <cmath>
#include <string>

namespace vs_nav_sim {

/// A planar pose: position in metres, heading in radians (REP 103: x forward, y left).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// An RGB colour, each channel in [0, 1].
struct Color {
  double r = 0.7;
  double g = 0.7;
  double b = 0.7;
};

/// Wraps an angle to (-pi, pi].
inline double normalizeAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

inline double deg2rad(double d) { return d * M_PI / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / M_PI; }

/// Composition a ⊕ b of planar poses (b expressed in a's frame).
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, normalizeAngle(a.theta + b.theta)};
}

/// Inverse ⊖a of a planar pose.
inline Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, normalizeAngle(-a.theta)};
}

}  // namespace vs_nav_sim
