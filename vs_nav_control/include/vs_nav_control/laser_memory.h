// The laser-point memory: what the laser has seen lately, kept in odom for what it cannot
// see now (behind its field of view, inside its minimum range). The emergency stop and the
// collision predictions look at it as well as at the latest scan. No ROS.
#pragma once

#include <limits>
#include <unordered_map>
#include <vector>

#include "vs_nav_control/types.h"

namespace vs_nav_control {

class LaserMemory {
 public:
  /// `duration`: s a point is remembered; `cell`: m, points are thinned to one per cell.
  LaserMemory(double duration, double cell) : duration_(duration), cell_(cell) {}

  /// One scan's points (odom) taken at `stamp`: each replaces what its cell held, and the
  /// points older than `duration` are forgotten (only a scan makes the memory forget).
  void add(const vs_nav_obstacles::Points& scan, double stamp);
  /// The same, and first forgets what this scan, taken from `origin` (odom), sees through: a
  /// remembered point closer than every point of the scan in its direction (1-degree
  /// bins and their neighbours, by `margin` m) is gone — or was never there: the odometry drifted since it was
  /// seen (a turn in place misjudged by a few percent moves a door's edges seen before it
  /// into the doorway). Directions the scan has no point in are kept (behind the laser, or
  /// free).
  void add(const vs_nav_obstacles::Points& scan, double stamp, const Vec2& origin, double margin = 0.15);

  /// The points within `reach` of `at` (odom) seen by scans stamped before `before`.
  vs_nav_obstacles::Points within(const Vec2& at, double reach,
                                  double before = std::numeric_limits<double>::infinity()) const;

  /// The points within `reach` of the robot (odom), in its base frame.
  std::vector<Vec2> aroundRobot(const Pose2D& robot, double reach) const;

  std::size_t size() const { return points_.size(); }

 private:
  struct Remembered {
    Vec2 p;
    double stamp;
  };
  double duration_, cell_;
  std::unordered_map<long long, Remembered> cells_;
  std::vector<Remembered> points_;  ///< the same, flat: iterated every cycle
};

}  // namespace vs_nav_control
