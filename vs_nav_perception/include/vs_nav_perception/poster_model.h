// A planar poster's shape: its four corners in its own frame, given by its printed size or
// measured (poster_structure.h). What PnP fits the tracked corners to (§3.5.5.1). No ROS.
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Dense>

namespace vs_nav_perception {

/// The corners in the poster's frame: x to the right, y down, z = 0, origin at the
/// centroid; TL, TR, BR, BL (the reference region's order). Metres.
struct PosterModel {
  std::array<Eigen::Vector3d, 4> corners;

  static PosterModel rectangle(double width, double height) {
    const double w = width / 2, h = height / 2;
    using V = Eigen::Vector3d;
    return PosterModel{{V(-w, -h, 0), V(w, -h, 0), V(w, h, 0), V(-w, h, 0)}};
  }
  /// mean of the top and bottom edges
  double width() const { return 0.5 * ((corners[1] - corners[0]).norm() + (corners[2] - corners[3]).norm()); }
  /// mean of the left and right edges
  double height() const { return 0.5 * ((corners[3] - corners[0]).norm() + (corners[2] - corners[1]).norm()); }
  double area() const {
    double a = 0;
    for (int i = 0; i < 4; ++i) {
      const auto& p = corners[i];
      const auto& q = corners[(i + 1) % 4];
      a += p.x() * q.y() - q.x() * p.y();
    }
    return std::abs(a) / 2;
  }
  PosterModel scaled(double k) const {
    PosterModel m = *this;
    for (auto& c : m.corners) c *= k;
    return m;
  }
};

}  // namespace vs_nav_perception
