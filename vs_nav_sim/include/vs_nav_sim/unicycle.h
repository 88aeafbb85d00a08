// Unicycle robot (thesis eq. 2.9) with velocity and acceleration limits. No ROS.
#pragma once

#include <string>

#include "vs_nav_common/unicycle.h"
#include "vs_nav_sim/types.h"

namespace vs_nav_sim {

/// (2.9) integrated exactly (vs_nav_common/unicycle.h).
using vs_nav_common::unicycleStep;

struct VelocityLimits {
  double max_v = 0.6;      ///< m/s, |v|
  double max_w = 1.5;      ///< rad/s, |ω|
  double max_acc_v = 1.0;  ///< m/s², |dv/dt|
  double max_acc_w = 3.0;  ///< rad/s², |dω/dt|
};

std::string validate(const VelocityLimits& l);

/// What the base does with a command: saturate it, then move towards it no faster than
/// the acceleration limits allow over `dt`.
using vs_nav_common::Twist2D;
Twist2D applyLimits(const Twist2D& current, const Twist2D& commanded, const VelocityLimits& l, double dt);

}  // namespace vs_nav_sim
