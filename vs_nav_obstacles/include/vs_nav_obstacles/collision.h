// Stage 9: collision prediction (thesis §2.3.1 "Collision Detection"): roll the unicycle
// (2.9) out over a horizon with the controller the robot will actually use, and check
// the robot's disc against the clusters' points. No ROS.
#pragma once

#include <functional>
#include <vector>

#include "vs_nav_common/unicycle.h"
#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

/// Exact step of the unicycle (2.9) with constant (v, w) over dt (vs_nav_common/unicycle.h).
using vs_nav_common::unicycleStep;

/// Velocity command (v m/s, w rad/s) for a predicted pose at time t s into the horizon.
using VelocityFunction = std::function<void(const Pose2D& pose, double t, double& v, double& w)>;

struct CollisionPrediction {
  bool collides = false;
  double time = 0.0;    ///< s into the horizon of the first contact
  int obstacle = -1;    ///< index into the point sets
  int point = -1;       ///< index of the point hit in that set
  Pose2D pose;          ///< predicted robot pose at contact
  int steps = 0;        ///< poses checked
};

/// Rolls out from `start` for `horizon` s in steps of `dt` s and reports the first pose
/// whose disc (radius `clearance` = robot radius + margin) contains a point of `obstacles`.
/// The start pose itself is checked. Non-finite velocities end the roll-out as a collision
/// at that time (the command cannot be trusted).
CollisionPrediction predictCollision(const std::vector<Points>& obstacles, const Pose2D& start,
                                     const VelocityFunction& velocity, double horizon, double dt, double clearance);

}  // namespace vs_nav_obstacles
