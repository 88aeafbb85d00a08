// Recent stamped 3-D poses, interpolated (the wheel odometry and the heading source of the stereo odometry).
#pragma once

#include <cstddef>
#include <optional>

#include "vs_nav_common/stamped_buffer.h"
#include "vs_nav_perception/pose3.h"

namespace vs_nav_perception {

/// A pose with the time it is for: a PoseHistory's, a heading source's fix.
struct StampedPose3 {
  double stamp = 0.0;  ///< s
  Pose3 pose = Pose3::Identity();
};

/// Recent stamped poses (the wheel odometry, for bridging): the pose at any stamp between
/// two of them, interpolated, or just after the newest.
class PoseHistory {
 public:
  explicit PoseHistory(double max_gap = 0.2, double max_extrapolation = 0.1, std::size_t capacity = 200)
      : max_gap_(max_gap), max_extrapolation_(max_extrapolation), poses_(capacity) {}
  /// Stamps must not go backwards (older ones are dropped).
  void add(double stamp, const Pose3& pose);
  /// Interpolated between the poses around `t` (at most max_gap s apart), or the newest
  /// before `t` when it is at most max_extrapolation s older; else nothing.
  std::optional<Pose3> at(double t) const;
  /// The same with the stamp the pose is for: `t` when interpolated, the newest pose's
  /// stamp when that is held.
  std::optional<StampedPose3> stampedAt(double t) const;

 private:
  double max_gap_, max_extrapolation_;
  vs_nav_common::StampedBuffer<Pose3> poses_;
};

}  // namespace vs_nav_perception
