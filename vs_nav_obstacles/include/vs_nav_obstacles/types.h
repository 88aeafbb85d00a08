// Plain types of the obstacle core. No ROS.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "vs_nav_common/pose2d.h"

namespace vs_nav_obstacles {

using Vec2 = Eigen::Vector2d;
using Points = std::vector<Vec2, Eigen::aligned_allocator<Vec2>>;

/// Planar pose (m, m, rad), REP 103.
using vs_nav_common::Pose2D;     // (vs_nav_common/pose2d.h: written once for every core)
using vs_nav_common::wrapAngle;

/// An axis-aligned box; empty (lo > hi) until a point is added.
struct Box {
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  void add(const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool empty() const { return lo.x() > hi.x(); }
  double diagonal() const { return empty() ? 0.0 : (hi - lo).norm(); }
  /// farther apart than `gate` along x or y (an empty box is apart from everything)
  bool apart(const Box& o, double gate) const {
    return empty() || o.empty() || lo.x() > o.hi.x() + gate || lo.y() > o.hi.y() + gate || hi.x() < o.lo.x() - gate ||
           hi.y() < o.lo.y() - gate;
  }
};

inline Box boundingBox(const Points& pts) {
  Box b;
  for (const auto& p : pts) b.add(p);
  return b;
}

/// z-component of the cross product (b - a) x (c - a): twice the signed area of the
/// triangle a, b, c — thesis (2.4). Positive when a, b, c turn counter-clockwise.
inline double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
}

}  // namespace vs_nav_obstacles
