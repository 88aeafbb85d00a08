// A pinhole camera's intrinsics in the ROS / OpenCV convention (pixel (0, 0) is the centre
// of the top-left pixel, u right, v down) and the pixel <-> normalized maps of thesis (1.13):
// the simulator renders through them, perception and the harness project with them.
// Header-only, no ROS.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>

namespace vs_nav_common {

struct PinholeIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< px
  int width = 0, height = 0;              ///< px

  /// A camera of focal length f (px) with its principal point at the image's centre.
  static PinholeIntrinsics centred(double f, int width, int height) {
    return PinholeIntrinsics{f, f, (width - 1) / 2.0, (height - 1) / 2.0, width, height};
  }
  Eigen::Matrix3d K() const {
    Eigen::Matrix3d k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
  Eigen::Matrix3d Kinv() const {
    Eigen::Matrix3d k;
    k << 1 / fx, 0, -cx / fx, 0, 1 / fy, -cy / fy, 0, 0, 1;
    return k;
  }
  /// m -> x = K⁻¹ m (1.13)
  Eigen::Vector2d normalize(const Eigen::Vector2d& m) const { return {(m.x() - cx) / fx, (m.y() - cy) / fy}; }
  Eigen::Vector2d denormalize(const Eigen::Vector2d& x) const { return {fx * x.x() + cx, fy * x.y() + cy}; }
  /// rad: the horizontal half angle of view on the narrower side of the principal point
  /// (what stays in view whichever way the poster drifts); 0 when unknown (fx or width not set)
  double halfHorizontalFov() const {
    if (!(fx > 0) || width <= 0) return 0.0;
    return std::atan(std::min(cx, width - 1.0 - cx) / fx);
  }
  /// the pixel lies on the image (up to the last pixels' centres)
  bool contains(const Eigen::Vector2d& m) const {
    return m.x() >= 0 && m.x() <= width - 1 && m.y() >= 0 && m.y() <= height - 1;
  }
};

/// "" when usable, else why not: an all-zero K (an uncalibrated camera_info), focal lengths,
/// the principal point (finite, on the image), the size.
inline std::string validate(const PinholeIntrinsics& K) {
  std::ostringstream os;
  if (K.fx == 0 && K.fy == 0 && K.cx == 0 && K.cy == 0)
    os << "K is all zero (an uncalibrated camera_info)";
  else if (!(K.fx > 0) || !(K.fy > 0) || !std::isfinite(K.fx) || !std::isfinite(K.fy))
    os << "focal lengths fx=" << K.fx << ", fy=" << K.fy << " must be finite and > 0";
  else if (K.width <= 0 || K.height <= 0)
    os << "image size " << K.width << "x" << K.height << " is not positive";
  else if (!std::isfinite(K.cx) || !std::isfinite(K.cy) || K.cx < 0 || K.cy < 0 || K.cx > K.width || K.cy > K.height)
    os << "principal point (" << K.cx << ", " << K.cy << ") must lie inside the image";
  return os.str();
}

}  // namespace vs_nav_common
