// The laser's mounting on the base from its full 3-D pose (tf): the scan plane must be
// level; a laser mounted upside down (roll π) sees its beams in the mirror and is turned
// back, not mirrored; a tilted one is refused. No ROS.
#pragma once

#include <string>

#include <Eigen/Core>

#include "vs_nav_obstacles/scan.h"
#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

struct LaserMounting {
  bool ok = false;
  Pose2D pose;            ///< the laser in the base frame, in the floor's plane (its x axis's yaw)
  bool upside_down = false;  ///< the scan's z axis points down: beam angles run clockwise seen from above
  double tilt = 0.0;      ///< rad between the scan plane and the floor
  std::string error;      ///< why not ok
};

/// From the rotation `R` (laser frame → base frame) and translation `t` of the laser in the
/// base frame; `max_tilt`: rad the scan plane may lean from level (beyond: refused).
LaserMounting laserMounting(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double max_tilt = 0.035);

/// `s` as a level, upright laser at the same pose would have measured it: for an upside-down
/// mounting the beams in reverse order over the mirrored angles (θ → −θ), else `s` itself.
ScanInput upright(const ScanInput& s, const LaserMounting& m);

}  // namespace vs_nav_obstacles
