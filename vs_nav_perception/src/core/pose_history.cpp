#include "vs_nav_perception/pose_history.h"

namespace vs_nav_perception {

void PoseHistory::add(double stamp, const Pose3& pose) {
  if (pose.matrix().allFinite()) poses_.add(stamp, pose);
}

std::optional<Pose3> PoseHistory::at(double t) const {
  const auto p = stampedAt(t);
  return p ? std::optional<Pose3>(p->pose) : std::nullopt;
}

std::optional<StampedPose3> PoseHistory::stampedAt(double t) const {
  const auto [before, after] = poses_.around(t);
  if (!before) return std::nullopt;
  if (after && after->stamp - before->stamp <= max_gap_) {
    return StampedPose3{t, interpolate(before->value, after->value, vs_nav_common::fractionBetween(*before, *after, t))};
  }
  if (t - before->stamp <= max_extrapolation_) return StampedPose3{before->stamp, before->value};
  return std::nullopt;
}

}  // namespace vs_nav_perception
