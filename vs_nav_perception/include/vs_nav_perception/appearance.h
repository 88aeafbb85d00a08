// Does the image look like the poster where a homography puts it? The check that lets a
// detection stand on few inliers: the current image is warped back into the reference's
// frame by G, at the resolution the poster has in the current image, and compared with the
// reference region by zero-mean normalised cross-correlation (invariant to gain and offset
// of the lighting). No ROS.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "vs_nav_perception/camera.h"

namespace vs_nav_perception {

struct AppearanceScore {
  double ncc = -1.0;      ///< in [-1, 1]; -1 when it could not be computed
  double visible = 0.0;   ///< the share of the region inside the current image
  int pixels = 0;         ///< compared
  std::string reason;     ///< why not computed
};

/// `reference` and `image`: 8-bit grey; `region`: the poster in the reference (convex);
/// `G`: reference -> current, pixels. Both are smoothed (sigma `blur` px at the compared
/// resolution) so that a pixel of misregistration does not decide.
AppearanceScore appearanceScore(const cv::Mat& reference, const Quad& region, const Mat3& G, const cv::Mat& image,
                                double blur = 1.0);

}  // namespace vs_nav_perception
