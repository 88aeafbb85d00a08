#include "vs_nav_control/safety.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vs_nav_common/unicycle.h"
#include "vs_nav_obstacles/collision.h"

namespace vs_nav_control {

std::string validate(const SafetyParams& p) {
  std::ostringstream os;
  if (!(p.v_max > 0) || !(p.w_max > 0)) os << "v_max and w_max must be > 0; ";
  if (!(p.acc_v > 0) || !(p.acc_w > 0)) os << "acc_v and acc_w must be > 0; ";
  if (!(p.robot_radius > 0)) os << "robot_radius must be > 0 m; ";
  if (!(p.stop_margin >= 0)) os << "stop_margin must be >= 0 m; ";
  if (!(p.stop_time >= 0)) os << "stop_time must be >= 0 s; ";
  return os.str();
}

Command limitCommand(const Command& desired, const Command& last, double dt, const SafetyParams& p) {
  const Command target = desired.finite() ? desired : Command{};
  const Command prev = last.finite() ? last : Command{};
  dt = std::isfinite(dt) ? std::clamp(dt, 0.0, 1.0) : 0.0;
  const vs_nav_common::Twist2D t =
      vs_nav_common::limitTwist({prev.v, prev.w}, {target.v, target.w}, {p.v_max, p.w_max, p.acc_v, p.acc_w}, dt);
  return Command{t.v, t.w};
}

bool emergencyStop(const std::vector<Vec2>& points, const Command& c, const SafetyParams& p) {
  const double r = p.robot_radius + p.stop_margin;
  const double r2 = r * r;
  const int steps = std::max(1, static_cast<int>(std::ceil(p.stop_time / 0.05)));
  const double dt = p.stop_time / steps;
  for (const auto& q : points) {
    // already inside the disc: only motion away from the point is allowed
    if (q.squaredNorm() <= r2) {
      if (std::abs(c.v) < 1e-6 && std::abs(c.w) > 0) continue;  // turning in place does not move the disc
      if (c.v * q.x() > 0 || std::abs(c.v) < 1e-6) return true;
      continue;
    }
    vs_nav_obstacles::Pose2D pose;
    for (int k = 0; k < steps; ++k) {
      pose = vs_nav_obstacles::unicycleStep(pose, c.v, c.w, dt);
      if ((q - Vec2(pose.x, pose.y)).squaredNorm() <= r2) return true;
    }
  }
  return false;
}

}  // namespace vs_nav_control
