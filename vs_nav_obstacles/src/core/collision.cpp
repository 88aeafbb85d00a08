#include "vs_nav_obstacles/collision.h"

#include <cmath>
#include <limits>

namespace vs_nav_obstacles {

CollisionPrediction predictCollision(const std::vector<Points>& obstacles, const Pose2D& start,
                                     const VelocityFunction& velocity, double horizon, double dt, double clearance) {
  CollisionPrediction out;
  if (!(dt > 0) || !std::isfinite(horizon) || !std::isfinite(clearance)) {
    out.collides = true;  // nonsense arguments: assume the worst
    return out;
  }
  // bounding boxes inflated by the clearance: most points are never looked at
  std::vector<Box> boxes;
  boxes.reserve(obstacles.size());
  for (const auto& o : obstacles) {
    Box b = boundingBox(o);
    b.lo.array() -= clearance;
    b.hi.array() += clearance;
    boxes.push_back(b);
  }
  const double r2 = clearance * clearance;
  const int steps = static_cast<int>(std::ceil(horizon / dt - 1e-9));
  Pose2D pose = start;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const Vec2 c(pose.x, pose.y);
    out.steps = k + 1;
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      const Box& b = boxes[o];
      if (c.x() < b.lo.x() || c.x() > b.hi.x() || c.y() < b.lo.y() || c.y() > b.hi.y()) continue;
      for (std::size_t i = 0; i < obstacles[o].size(); ++i) {
        if ((obstacles[o][i] - c).squaredNorm() <= r2) {
          out.collides = true;
          out.time = t;
          out.obstacle = static_cast<int>(o);
          out.point = static_cast<int>(i);
          out.pose = pose;
          return out;
        }
      }
    }
    if (k == steps) break;
    double v = 0, w = 0;
    velocity(pose, t, v, w);
    if (!std::isfinite(v) || !std::isfinite(w)) {
      out.collides = true;
      out.time = t;
      out.pose = pose;
      return out;
    }
    pose = unicycleStep(pose, v, w, dt);
  }
  out.pose = pose;
  return out;
}

}  // namespace vs_nav_obstacles
