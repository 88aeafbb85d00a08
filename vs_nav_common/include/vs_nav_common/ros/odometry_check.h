// Whether a nav_msgs/Odometry can be used at all: every odometry consumer's first check.
#pragma once

#include <cmath>
#include <string>

#include <nav_msgs/Odometry.h>

namespace vs_nav_common {

/// |q| may be this far from 1: a driver's rounding passes, a zero or unnormalised quaternion
/// (whose yaw tf2::getYaw would still return) does not.
constexpr double kQuaternionNormTolerance = 0.01;

/// Why the message cannot be used ("" when it can): a non-finite position, orientation,
/// velocity or covariance (they are passed on: the laser odometry's output carries the
/// wheels'), or an orientation that is not a unit quaternion.
inline std::string odometryProblem(const nav_msgs::Odometry& m) {
  const auto& p = m.pose.pose.position;
  const auto& q = m.pose.pose.orientation;
  const auto& v = m.twist.twist;
  for (double x : {p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.linear.x, v.linear.y, v.linear.z, v.angular.x, v.angular.y,
                   v.angular.z})
    if (!std::isfinite(x)) return "a non-finite pose or velocity";
  for (const auto* c : {&m.pose.covariance, &m.twist.covariance})
    for (double x : *c)
      if (!std::isfinite(x)) return "a non-finite covariance";
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance)
    return "an orientation that is not a unit quaternion (|q| = " + std::to_string(norm) + ")";
  return "";
}

}  // namespace vs_nav_common
