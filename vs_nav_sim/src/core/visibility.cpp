#include "vs_nav_sim/visibility.h"

#include <cmath>

namespace vs_nav_sim {

std::array<Eigen::Vector3d, 4> posterCorners(const Poster& p) {
  // The printed face looks along n = (cos yaw, sin yaw). A viewer in front looks along -n;
  // their right is -n turned clockwise: r = (-sin yaw, cos yaw).
  const Eigen::Vector3d r(-std::sin(p.yaw), std::cos(p.yaw), 0.0), up(0, 0, 1);
  const Eigen::Vector3d w = p.width / 2 * r, h = p.height / 2 * up;
  return {p.center - w + h, p.center + w + h, p.center + w - h, p.center - w - h};
}

bool inSight(const PhysicsWorld& physics, const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double margin) {
  const Eigen::Vector3d d = target - eye;
  const double length = d.norm() - margin;
  if (!(length > 0)) return true;
  return !std::isfinite(physics.castRay(eye, d.normalized(), length));
}

bool posterUnoccluded(const PhysicsWorld& physics, const Poster& p, const Eigen::Vector3d& eye, double margin) {
  if (!inSight(physics, eye, p.center, margin)) return false;
  for (const auto& c : posterCorners(p))
    if (!inSight(physics, eye, c, margin)) return false;
  return true;
}

}  // namespace vs_nav_sim
