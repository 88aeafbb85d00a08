#include "vs_nav_perception/odometry_history.h"

#include "vs_nav_common/unicycle.h"
#include "vs_nav_perception/pose3.h"

namespace vs_nav_perception {


std::optional<Pose3> odometryAt(const OdometryHistory& odom, double t, double max_gap, double max_extrapolation,
                                std::optional<OdometryVariance>* variance) {
  const auto [before, after] = odom.around(t);
  if (!before) return std::nullopt;
  if (variance) *variance = before->value.variance;
  if (before->stamp == t) return before->value.T_odom_base;
  if (after && after->stamp - before->stamp <= max_gap)
    return interpolatePose(before->value.T_odom_base, before->stamp, after->value.T_odom_base, after->stamp, t);
  // the newest odometry is older than the image (it usually is, by up to a period)
  if (!after && t - before->stamp <= max_extrapolation)
    return extrapolatePlanar(before->value.T_odom_base, before->value.v, before->value.w, t - before->stamp);
  return std::nullopt;
}

Pose3 interpolatePose(const Pose3& a, double ta, const Pose3& b, double tb, double t) {
  return interpolate(a, b, tb - ta != 0 ? (t - ta) / (tb - ta) : 0.0);
}

Pose3 extrapolatePlanar(const Pose3& T, double v, double w, double dt) {
  const vs_nav_common::Pose2D arc = vs_nav_common::unicycleStep({}, v, w, dt);
  Pose3 step = Pose3::Identity();
  step.translation() = Eigen::Vector3d(arc.x, arc.y, 0.0);
  step.linear() = Eigen::AngleAxisd(w * dt, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T * step;
}

}  // namespace vs_nav_perception
