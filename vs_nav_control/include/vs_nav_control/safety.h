// What keeps the robot safe whatever the controllers say: velocity and acceleration limits,
// an emergency stop when the laser sees something inside the robot's disc plus a margin in
// the direction of motion, and commands that are never NaN or infinite. No ROS.
#pragma once

#include <string>
#include <vector>

#include "vs_nav_control/types.h"

namespace vs_nav_control {

struct SafetyParams {
  double v_max = 0.4;       ///< m/s
  double w_max = 1.0;       ///< rad/s
  double acc_v = 0.8;       ///< m/s²
  double acc_w = 2.0;       ///< rad/s²
  double robot_radius = 0.25;  ///< m
  double stop_margin = 0.05;   ///< m beyond the radius
  double stop_time = 0.4;      ///< s of motion ahead checked by the emergency stop
};

std::string validate(const SafetyParams& p);

/// Saturates the command and limits its change from `last` over dt; non-finite input gives
/// a controlled stop (braking at the acceleration limits).
Command limitCommand(const Command& desired, const Command& last, double dt, const SafetyParams& p);

/// True when a point (base frame, the laser's points) lies inside the disc of radius
/// robot_radius + stop_margin swept by the motion (v, w) over stop_time (and the current
/// disc, when moving towards the point).
bool emergencyStop(const std::vector<Vec2>& points, const Command& c, const SafetyParams& p);

}  // namespace vs_nav_control
