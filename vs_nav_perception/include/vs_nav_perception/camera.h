// Pinhole camera intrinsics and the pixel <-> normalized conversions of thesis (1.13). No ROS.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace vs_nav_perception {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< px (ROS convention: pixel centres at integers)
  int width = 0, height = 0;              ///< px

  Mat3 K() const;
  Mat3 Kinv() const;
  /// A pinhole camera of focal length f (px) with its principal point at the image's centre.
  static Intrinsics centred(double f, int width, int height) {
    return Intrinsics{f, f, (width - 1) / 2.0, (height - 1) / 2.0, width, height};
  }
  /// m -> x = K⁻¹ m (1.13)
  Vec2 normalize(const Vec2& m) const { return Vec2((m.x() - cx) / fx, (m.y() - cy) / fy); }
  Vec2 denormalize(const Vec2& x) const { return Vec2(fx * x.x() + cx, fy * x.y() + cy); }
};

/// "" when usable, else why not (all-zero K, non-positive focal lengths, bad size).
std::string validate(const Intrinsics& K);

/// The four corners of a region, in image order: top-left, top-right, bottom-right,
/// bottom-left (pixels).
using Quad = std::vector<Vec2>;

/// Maps a pixel through a homography (homogeneous division); `w` receives the third
/// coordinate (its sign says whether the point is in front of the camera).
Vec2 transfer(const Mat3& G, const Vec2& m, double* w = nullptr);
Quad transfer(const Mat3& G, const Quad& q);

/// True for a convex quadrilateral with vertices in a consistent order.
bool isConvexQuad(const Quad& q);
double quadArea(const Quad& q);

/// The homography that maps the four corners `from` onto `to` (pixels).
Mat3 homographyFromCorners(const Quad& from, const Quad& to);

}  // namespace vs_nav_perception
