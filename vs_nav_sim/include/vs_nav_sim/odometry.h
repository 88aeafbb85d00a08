// Wheel odometry that drifts like a real one: scale errors, a heading drift per metre and
// random-walk noise on every increment. No ROS.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "vs_nav_common/unicycle.h"
#include "vs_nav_sim/types.h"

namespace vs_nav_sim {

struct OdometryModel {
  double linear_scale = 1.01;   ///< reported distance / true distance (1 = exact)
  double angular_scale = 1.02;  ///< reported rotation / true rotation
  double heading_drift = 0.005; ///< rad of heading error added per metre travelled (signed)
  double linear_noise = 0.01;   ///< std. dev. of the distance error, m per sqrt(m)
  double angular_noise = 0.01;  ///< std. dev. of the heading error, rad per sqrt(rad) turned
};

std::string validate(const OdometryModel& m);

/// The odometry's honest covariance: what the drift model accumulates over `distance` m
/// travelled, variance of x and y (m²) and of the yaw (rad²); and of the reported twist's v
/// (m²/s²) and w (rad²/s²).
struct OdometryCovariance {
  double xy = 0.0, yaw = 0.0, v = 0.0, w = 0.0;
};
OdometryCovariance odometryCovariance(const OdometryModel& m, double distance, const vs_nav_common::Twist2D& reported);

/// Integrates true motion increments into a drifting odometry pose (frame `odom`, which
/// coincides with base_link at the start).
class WheelOdometry {
 public:
  WheelOdometry(const OdometryModel& model, std::uint64_t seed);

  /// Feeds one true motion increment of the robot (distance ds along the arc, rotation
  /// dtheta) and returns the odometry increment applied.
  void update(double ds, double dtheta);

  /// Reported velocities for a true twist (what the encoders would say).
  double reportedV(double v) const { return v * model_.linear_scale; }
  double reportedW(double v, double w) const { return w * model_.angular_scale + model_.heading_drift * std::abs(v); }

  const Pose2D& pose() const { return pose_; }
  double distance() const { return distance_; }
  void reset(std::uint64_t seed);

 private:
  OdometryModel model_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Pose2D pose_;
  double distance_ = 0.0;
};

}  // namespace vs_nav_sim
