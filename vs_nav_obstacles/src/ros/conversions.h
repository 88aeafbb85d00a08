// Message <-> core conversions of vs_nav_obstacles (no maths here).
#pragma once

#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>
#include <vs_nav_msgs/ObstacleArray.h>

#include "vs_nav_obstacles/pipeline.h"

namespace vs_nav_obstacles {

ScanInput toScanInput(const sensor_msgs::LaserScan& scan);

std::string statusText(ScanStatus s, const std::string& message);

/// `curve_samples`: samples per spline piece in the message's sampled curve.
vs_nav_msgs::ObstacleArray toMsg(const Extraction& ex, const std_msgs::Header& header, int curve_samples);

struct MarkerStyle {
  double d0 = 0.45;      ///< m, envelope ξ0 drawn around each spline
  double d_plus = 0.75;  ///< m, envelope ξ+
  int curve_samples = 10;
  double lifetime = 0.0; ///< s, 0 = until replaced
};

/// Everything rviz should draw for one scan: a DELETEALL first (no stale markers), then
/// per obstacle the points, polygonal chain (orange), convex chain (red), B-spline
/// (green, as Fig. 2.11), envelopes ξ0 / ξ+ (blue) and its id as text.
visualization_msgs::MarkerArray toMarkers(const Extraction& ex, const std_msgs::Header& header, const MarkerStyle& style);

}  // namespace vs_nav_obstacles
