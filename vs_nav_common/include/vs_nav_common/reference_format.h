// A goal's reference as it travels in flat lists (the action's goal, the detector's goal
// message, the detector's launch parameters): the poster's region in the reference image and
// its printed size, checked alike everywhere. Header-only, no ROS.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace vs_nav_common {

/// "" when `region` is 8 finite numbers (u0 v0 .. u3 v3, px: TL, TR, BR, BL) or empty (the
/// whole image), else why not.
inline std::string checkReferenceRegion(const std::vector<double>& region) {
  bool finite = true;
  for (double x : region) finite = finite && std::isfinite(x);
  if ((region.empty() || region.size() == 8) && finite) return "";
  return "region must be 8 finite numbers (u0 v0 .. u3 v3, px) or empty, got " + std::to_string(region.size()) +
         (finite ? "" : " with a non-finite one");
}

/// The four corners (u, v) in order make a convex quadrilateral, either orientation, with
/// no three in line.
inline bool isConvexQuad(const double (&u)[4], const double (&v)[4]) {
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4, k = (i + 2) % 4;
    const double z = (u[j] - u[i]) * (v[k] - v[j]) - (v[j] - v[i]) * (u[k] - u[j]);
    if (!std::isfinite(z) || std::abs(z) < 1e-9) return false;
    const int s = z > 0 ? 1 : -1;
    if (sign == 0) sign = s;
    else if (s != sign) return false;
  }
  return true;
}

/// "" when `region` (checked by checkReferenceRegion) is empty or a convex quadrilateral
/// inside a `width` x `height` px image (half a pixel beyond its edge pixels allowed), as the
/// detector takes it; else why not.
inline std::string checkRegionInImage(const std::vector<double>& region, int width, int height) {
  if (region.size() != 8) return checkReferenceRegion(region);
  double u[4], v[4];
  for (int i = 0; i < 4; ++i) u[i] = region[2 * i], v[i] = region[2 * i + 1];
  if (!isConvexQuad(u, v)) return "region is not a convex quadrilateral (corners TL TR BR BL)";
  for (int i = 0; i < 4; ++i)
    if (!(u[i] >= -0.5 && v[i] >= -0.5 && u[i] <= width - 0.5 && v[i] <= height - 0.5))
      return "region corner " + std::to_string(i) + " (" + std::to_string(u[i]) + ", " + std::to_string(v[i]) +
             ") lies outside the " + std::to_string(width) + "x" + std::to_string(height) + " image";
  return "";
}

/// "" when `size` is [width, height] in m, both finite and > 0, or empty (not given: measured
/// from the motion), else why not.
inline std::string checkPosterSize(const std::vector<double>& size) {
  if (size.empty()) return "";
  if (size.size() == 2 && std::isfinite(size[0]) && std::isfinite(size[1]) && size[0] > 0 && size[1] > 0) return "";
  return "poster_size must be [width, height] in m, both > 0, or empty";
}

}  // namespace vs_nav_common
