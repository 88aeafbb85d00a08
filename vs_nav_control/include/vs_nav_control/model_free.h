// A model-free step out of a concavity (the thesis's own suggestion, Perspective: VFH or a
// dynamic-window check on the laser points): where the convex model gives no way round —
// the robot stands inside the concave part of an obstacle, within the hull of its points —
// a dynamic window of (v, w) is rolled out against the points and the command that brings
// the robot nearest the concavity's opening, without contact, is chosen, until the robot
// is outside and the model-based avoidance takes over again. No ROS.
#pragma once

#include <string>
#include <vector>

#include "vs_nav_control/types.h"
#include "vs_nav_obstacles/types.h"

namespace vs_nav_control {

struct ModelFreeParams {
  double v_max = 0.2;      ///< m/s: the fastest forward sample (the avoidance's speed)
  double w_max = 1.0;      ///< rad/s
  double horizon = 2.0;    ///< s each sample is rolled out
  double dt = 0.2;         ///< s between the roll-out's poses
  double clearance = 0.3;  ///< m: robot radius + margin, no point closer
  int v_samples = 5;       ///< forward speeds in [0, v_max]
  int w_samples = 11;      ///< turn rates in [-w_max, w_max]
};

std::string validate(const ModelFreeParams& p);

struct ModelFreeStep {
  Command command;         ///< (0, 0) when every sample, turning in place too, touches a point
  bool found = false;      ///< a sample without contact
  double progress = 0.0;   ///< m the chosen sample brings the robot nearer `toward`
};

/// The dynamic-window step: every (v, w) sample rolled out `horizon` s from `robot`
/// (odom) against `points` (odom); of those without contact, the one whose end is nearest
/// `toward` (ties: the faster). Turning in place is a sample: with nothing forward free,
/// the robot turns to face `toward`.
ModelFreeStep modelFreeStep(const vs_nav_obstacles::Points& points, const Pose2D& robot, const Vec2& toward,
                            const ModelFreeParams& p);

}  // namespace vs_nav_control
