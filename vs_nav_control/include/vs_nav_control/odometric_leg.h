// The odometric leg of a route (ours; the thesis's Perspective: navigating between a
// sequence of landmarks): the next waypoint's poster cannot be seen from the waypoint
// before, so the robot drives towards where the route was taught to put it — a pose in odom
// from the previous waypoint and `from_previous` — while the detector looks for the poster.
// The go-to-point law below is the goal-driven motion the avoidance supervisor blends with,
// as the virtual line of §3.5.5.3 is when no poster is known. No ROS.
#pragma once

#include <string>

#include "vs_nav_control/types.h"

namespace vs_nav_control {

struct OdometricLegParams {
  double speed = 0.3;               ///< m/s forward on the leg, facing its end
  double turn_gain = 1.2;           ///< 1/s: w = turn_gain · bearing error
  double w_max = 0.6;               ///< rad/s
  double slow_distance = 0.8;       ///< m: closer than this to the leg's end, the speed falls in proportion
  double position_tolerance = 0.25; ///< m: the leg ends this close to its end (by odometry)
  double heading_tolerance = 0.1;   ///< rad: then it turns in place to the waypoint's heading (facing its poster) within this
  double max_time = 240.0;          ///< s on one leg (avoidances included) before the waypoint fails
};

std::string validate(const OdometricLegParams& p);

/// The leg's command at pose `q` (odom) towards its end `end` (odom): a turn towards the
/// end, forward as far as the bearing allows (v·cos e, none beyond ±90°), slowing within
/// slow_distance; zero at the end.
Command legCommand(const Pose2D& q, const Pose2D& end, const OdometricLegParams& p);

/// The turn in place at the leg's end to the waypoint's heading (w = turn_gain · e, limited).
Command legAlignCommand(const Pose2D& q, const Pose2D& end, const OdometricLegParams& p);

}  // namespace vs_nav_control
