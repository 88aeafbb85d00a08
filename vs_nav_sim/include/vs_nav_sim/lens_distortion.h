// A camera lens as a real one is: the plumb_bob model (OpenCV's k1 k2 p1 p2 k3) applied to
// the pinhole render, so the camera's images and camera_info are what a calibrated USB
// camera gives. No ROS.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vs_nav_sim/camera.h"

namespace vs_nav_sim {

class LensDistortion {
 public:
  /// `D`: k1 k2 p1 p2 k3. Throws std::invalid_argument when D has not 5 finite values, or
  /// when the lens folds over inside the image (the model is not invertible there).
  LensDistortion(const PinholeIntrinsics& K, const std::vector<double>& D);

  /// The distorted image of a pinhole render with intrinsics K: each pixel takes the render
  /// at the ideal point its ray hits (maps computed once); pixels whose ray leaves the
  /// render (the corners of a barrel lens) are black.
  cv::Mat apply(const cv::Mat& pinhole) const;

 private:
  cv::Mat map1_, map2_;
};

/// True when some coefficient is not zero.
bool hasDistortion(const std::vector<double>& D);

}  // namespace vs_nav_sim
