// Pinhole camera intrinsics and the pixel <-> normalized conversions of thesis (1.13). No ROS.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "vs_nav_common/pinhole.h"
#include "vs_nav_perception/pose3.h"

namespace vs_nav_perception {

/// Pinhole intrinsics, normalize / denormalize (1.13), validate: vs_nav_common/pinhole.h.
using Intrinsics = vs_nav_common::PinholeIntrinsics;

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

/// The quads of flat corner lists (u0 v0 .. u3 v3 per quad, px): the first one, or the one of
/// largest area (the simulator's render gives every poster wholly in view); empty when none.
Quad quadOf(const std::vector<double>& corners);
Quad largestQuad(const std::vector<double>& corners);

/// The homography that maps the four corners `from` onto `to` (pixels).
Mat3 homographyFromCorners(const Quad& from, const Quad& to);

}  // namespace vs_nav_perception
