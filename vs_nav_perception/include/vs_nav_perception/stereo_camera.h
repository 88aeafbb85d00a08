// A rectified stereo pair's geometry: triangulation (B.36) and projection (B.37)-(B.38).
#pragma once

#include <string>

#include "vs_nav_common/pinhole.h"
#include "vs_nav_perception/pose3.h"

namespace vs_nav_perception {

/// A rectified stereo pair: both views share K; the right camera sits `baseline` m along
/// the left camera's x axis (right P[0][3] = -fx * baseline).
struct StereoCamera : vs_nav_common::PinholeIntrinsics {
  double baseline = 0;  ///< m
};

/// "" when usable, else why not: the intrinsics' first problem (vs_nav_common/pinhole.h), and the baseline's.
std::string validate(const StereoCamera& c);

/// The pair from the rectified projection matrices (3×4, row-major, ROS camera_info P) of
/// the left and right views: fx, fy, cx, cy of the left, baseline = −P_right[3] / fx. ""
/// or why the two do not make a rectified pair (then also `validate`'s reasons).
std::string stereoCameraFromProjections(const double* P_left, const double* P_right, int width, int height,
                                        StereoCamera& out);

/// (B.36): the point seen at `left` and `right` (px, same row) in the left camera frame
/// (x right, y down, z forward), m. The disparity left.x - right.x must be > 0.
Vec3 triangulate(const StereoCamera& c, const Vec2& left, const Vec2& right);

/// (B.37)-(B.38): where a point of the current left camera frame projects in the current
/// left (d = 0) and right (d = b) images.
Vec2 projectLeft(const StereoCamera& c, const Vec3& X);
Vec2 projectRight(const StereoCamera& c, const Vec3& X);
/// Y (current left camera frame) in front of the camera and projecting within `threshold` px
/// of `left` and of `right`, each.
bool reprojectsWithin(const StereoCamera& c, const Vec3& Y, const Vec2& left, const Vec2& right, double threshold);

}  // namespace vs_nav_perception
