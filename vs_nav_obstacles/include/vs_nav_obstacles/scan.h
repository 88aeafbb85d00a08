// Stage 1: a laser scan as points (thesis 2.1), with every invalid reading breaking the
// sequence. No ROS: the nodelet fills ScanInput from sensor_msgs/LaserScan.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

struct ScanInput {
  double angle_min = 0.0;        ///< rad, first beam
  double angle_max = 0.0;        ///< rad, last beam (checked against angle_min + (n-1) inc)
  double angle_increment = 0.0;  ///< rad, > 0
  double range_min = 0.0;        ///< m
  double range_max = 0.0;        ///< m
  std::vector<float> ranges;     ///< m; NaN, ±inf, < range_min or > range_max are invalid
  std::size_t intensities = 0;   ///< number of intensities (0 or ranges.size())
};

/// Why a scan cannot be used; kOk when it can.
enum class ScanStatus { kOk, kEmpty, kBadGeometry, kBadRangeLimits, kIntensityMismatch, kNoValidReading, kTooFewReadings };

/// Checks a scan's geometry; returns kOk or a status with a message naming the problem.
ScanStatus validateScan(const ScanInput& s, std::string* message);

struct ScanPoint {
  Eigen::Vector2f laser;  ///< m, laser frame (2.1); float keeps the points small (µm at 80 m)
  Eigen::Vector2f base;   ///< m, base frame
  float range = 0.0f;    ///< m
  float angle = 0.0f;    ///< rad, laser frame
  int beam = 0;          ///< index in the scan
  bool gap_before = false;  ///< an invalid reading (or the scan's start) precedes this point
};

/// Converts the valid readings of `s` to points, in the laser frame and in the base frame
/// given the laser's pose in it. Invalid readings never become points; the point after
/// one carries gap_before. `cos_sin` caches the beam directions (reused while the scan's
/// geometry stays the same).
class ScanConverter {
 public:
  void convert(const ScanInput& s, const Pose2D& laser_in_base, std::vector<ScanPoint>& out);

 private:
  double angle_min_ = 0, increment_ = 0;
  std::vector<double> cos_, sin_;
};

}  // namespace vs_nav_obstacles
