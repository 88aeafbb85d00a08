// A camera's lens model as camera_info gives it, and the rectified view the detector and
// the tracker work in (that of image_proc's image_rect: intrinsics from P). No ROS.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vs_nav_perception/camera.h"

namespace vs_nav_perception {

/// sensor_msgs/CameraInfo's calibration, without ROS (row-major matrices).
struct CameraCalibration {
  int width = 0, height = 0;             ///< px
  std::string distortion_model;          ///< plumb_bob, rational_polynomial, equidistant (or "" with no D)
  std::vector<double> D;                 ///< distortion coefficients (all zero or empty: none)
  std::array<double, 9> K{};             ///< the raw image's intrinsics
  std::array<double, 9> R{};             ///< rectification rotation (all zero: identity)
  std::array<double, 12> P{};            ///< the rectified image's projection (all zero: K's)

  bool operator==(const CameraCalibration& o) const;
  bool operator!=(const CameraCalibration& o) const { return !(*this == o); }
};

/// True when some coefficient of D is not zero.
bool hasDistortion(const CameraCalibration& c);

/// The images the perception sees are pinhole images with intrinsics(): a raw image with
/// distortion is undistorted by maps computed once (at construction); an input already
/// rectified (`input_rectified`, image_rect) or without distortion is used as it comes.
/// The intrinsics are P's (K's when P is all zero), as image_geometry's rectified camera.
class Rectifier {
 public:
  /// Throws std::invalid_argument saying why the calibration cannot be used (all-zero K, a
  /// distortion model not handled, the wrong number of coefficients, no size).
  Rectifier(const CameraCalibration& c, bool input_rectified);

  const Intrinsics& intrinsics() const { return intrinsics_; }
  const CameraCalibration& calibration() const { return calibration_; }
  bool inputRectified() const { return input_rectified_; }
  /// True when rectify() remaps (a raw image with distortion).
  bool undistorts() const { return !map1_.empty(); }

  /// The image in the rectified view (the same buffer when nothing is to be done); throws
  /// std::invalid_argument when its size is not the calibration's.
  cv::Mat rectify(const cv::Mat& image) const;

  /// One line for logs and diagnostics: the model and what rectify() does.
  std::string describe() const;

 private:
  CameraCalibration calibration_;
  bool input_rectified_;
  Intrinsics intrinsics_;
  cv::Mat map1_, map2_;
};

/// The rectifier for a camera_info that may repeat at the frame rate: `current` while the
/// calibration is the same (the maps are computed once), a new one when it changes, nothing
/// with `problem` set when it cannot be used.
std::shared_ptr<const Rectifier> updateRectifier(const std::shared_ptr<const Rectifier>& current,
                                                 const CameraCalibration& c, bool input_rectified,
                                                 std::string* problem);

}  // namespace vs_nav_perception
