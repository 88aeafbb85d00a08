#include "vs_nav_control/laser_memory.h"

#include "vs_nav_control/avoidance_supervisor.h"

#include <algorithm>
#include <cmath>

#include "vs_nav_obstacles/pose2d.h"

namespace vs_nav_control {

void LaserMemory::add(const vs_nav_obstacles::Points& scan, double stamp) {
  for (const auto& q : scan) {
    const long long ix = static_cast<long long>(std::floor(q.x() / cell_));
    const long long iy = static_cast<long long>(std::floor(q.y() / cell_));
    cells_[(ix << 32) ^ (iy & 0xffffffffLL)] = Remembered{q, stamp};
  }
  points_.clear();
  for (auto it = cells_.begin(); it != cells_.end();) {
    if (stamp - it->second.stamp > duration_) {
      it = cells_.erase(it);
    } else {
      points_.push_back(it->second);
      ++it;
    }
  }
}

void LaserMemory::add(const vs_nav_obstacles::Points& scan, double stamp, const Vec2& origin, double margin) {
  // 1-degree bins
  constexpr int kBins = 360;
  std::vector<double> nearest(kBins, std::numeric_limits<double>::infinity());
  auto bin = [&](const Vec2& q) {
    const double a = std::atan2(q.y() - origin.y(), q.x() - origin.x());
    return std::clamp(static_cast<int>(std::floor((a + M_PI) / (2 * M_PI) * kBins)), 0, kBins - 1);
  };
  for (const auto& q : scan) {
    const int b = bin(q);
    nearest[b] = std::min(nearest[b], (q - origin).norm());
  }
  for (auto it = cells_.begin(); it != cells_.end();) {
    const Vec2& q = it->second.p;
    // the nearest of its bin and both neighbours (a remembered point at the edge of what is
    // seen now is not cleared by a beam passing just beside it); inf: no point there
    const int b = bin(q);
    const double seen = std::min({nearest[(b + kBins - 1) % kBins], nearest[b], nearest[(b + 1) % kBins]});
    if (std::isfinite(seen) && (q - origin).norm() < seen - margin) it = cells_.erase(it);
    else ++it;
  }
  add(scan, stamp);
}

vs_nav_obstacles::Points LaserMemory::within(const Vec2& at, double reach, double before) const {
  return pointsWithin(
      points_, at, reach, [](const auto& m) -> const Vec2& { return m.p; }, [before](const auto& m) { return m.stamp < before; });
}

std::vector<Vec2> LaserMemory::aroundRobot(const Pose2D& robot, double reach) const {
  std::vector<Vec2> near;
  const Pose2D odom_in_base = vs_nav_obstacles::inverse(robot);
  const Vec2 at(robot.x, robot.y);
  for (const auto& m : points_)
    if ((m.p - at).squaredNorm() < reach * reach) near.push_back(vs_nav_obstacles::transformPoint(odom_in_base, m.p));
  return near;
}

}  // namespace vs_nav_control
