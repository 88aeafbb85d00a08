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
  return "region must be 8 finite numbers (u0 v0 .. u3 v3, px) or empty, got " + std::to_string(region.size());
}

/// "" when `size` is [width, height] in m, both finite and > 0, or empty (not given: measured
/// from the motion), else why not.
inline std::string checkPosterSize(const std::vector<double>& size) {
  if (size.empty()) return "";
  if (size.size() == 2 && std::isfinite(size[0]) && std::isfinite(size[1]) && size[0] > 0 && size[1] > 0) return "";
  return "poster_size must be [width, height] in m, both > 0, or empty";
}

}  // namespace vs_nav_common
