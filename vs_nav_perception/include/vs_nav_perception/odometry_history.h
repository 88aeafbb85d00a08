// The wheel odometry at an image's stamp: the messages around it interpolated, or the newest
// moved on with its own twist (a 50 Hz odometry is up to 20 ms from a 30 Hz image: a degree
// at 1 rad/s). No ROS.
#pragma once

#include <optional>

#include <Eigen/Geometry>

#include "vs_nav_common/stamped_buffer.h"

namespace vs_nav_perception {

/// The odometry's own accumulated uncertainty at a frame (nav_msgs/Odometry's pose
/// covariance): variance of x (and y), m², and of the yaw, rad². Its growth while the
/// poster is out of view is the estimate's motion uncertainty.
struct OdometryVariance {
  double xy = 0.0, yaw = 0.0;
};

/// One odometry message: base_link in odom, its twist (v m/s, w rad/s), its variances
/// (none when it gives none).
struct OdometrySample {
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();
  double v = 0.0, w = 0.0;
  std::optional<OdometryVariance> variance;
};

using OdometryHistory = vs_nav_common::StampedBuffer<OdometrySample>;

/// base_link in odom at `t`: between the samples around it when they are at most `max_gap` s
/// apart, else the newest before it moved on with its twist when at most `max_extrapolation`
/// s older; nothing otherwise. `variance`: the sample before t's, when there is one.
std::optional<Eigen::Isometry3d> odometryAt(const OdometryHistory& odom, double t, double max_gap,
                                            double max_extrapolation, std::optional<OdometryVariance>* variance);

/// The pose at time t between poses a (at ta) and b (at tb): translation linearly, rotation
/// by slerp; t outside [ta, tb] extrapolates the same way.
Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, double ta, const Eigen::Isometry3d& b, double tb,
                                  double t);

/// A base pose moved on by a planar twist (v m/s forward, w rad/s about z) for dt s: the
/// unicycle (2.9) integrated exactly.
Eigen::Isometry3d extrapolatePlanar(const Eigen::Isometry3d& T_odom_base, double v, double w, double dt);

}  // namespace vs_nav_perception
