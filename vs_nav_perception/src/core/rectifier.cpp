#include "vs_nav_perception/rectifier.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace vs_nav_perception {

namespace {

template <std::size_t N>
bool allZero(const std::array<double, N>& a) {
  return std::all_of(a.begin(), a.end(), [](double v) { return v == 0.0; });
}

/// Coefficients each model takes (image_geometry's and OpenCV's).
std::size_t coefficientsOf(const std::string& model) {
  if (model == "plumb_bob") return 5;
  if (model == "rational_polynomial") return 8;
  if (model == "equidistant") return 4;
  return 0;
}

}  // namespace

bool CameraCalibration::operator==(const CameraCalibration& o) const {
  return width == o.width && height == o.height && distortion_model == o.distortion_model && D == o.D && K == o.K &&
         R == o.R && P == o.P;
}

bool hasDistortion(const CameraCalibration& c) {
  return std::any_of(c.D.begin(), c.D.end(), [](double v) { return v != 0.0; });
}

Rectifier::Rectifier(const CameraCalibration& c, bool input_rectified)
    : calibration_(c), input_rectified_(input_rectified) {
  if (allZero(c.K))
    throw std::invalid_argument("camera_info K is all zero: the camera is not calibrated (camera_calibration gives K and D)");
  for (double v : c.K)
    if (!std::isfinite(v)) throw std::invalid_argument("camera_info K is not finite");
  for (double v : c.D)
    if (!std::isfinite(v)) throw std::invalid_argument("camera_info D is not finite");
  const bool from_P = !allZero(c.P);
  intrinsics_.fx = from_P ? c.P[0] : c.K[0];
  intrinsics_.fy = from_P ? c.P[5] : c.K[4];
  intrinsics_.cx = from_P ? c.P[2] : c.K[2];
  intrinsics_.cy = from_P ? c.P[6] : c.K[5];
  intrinsics_.width = c.width;
  intrinsics_.height = c.height;
  const std::string bad = validate(intrinsics_);
  if (!bad.empty()) throw std::invalid_argument("camera_info " + std::string(from_P ? "P" : "K") + ": " + bad);
  if (input_rectified || !hasDistortion(c)) return;

  const std::size_t n = coefficientsOf(c.distortion_model);
  if (n == 0)
    throw std::invalid_argument("camera_info distortion model '" + c.distortion_model +
                                "' is not handled (plumb_bob, rational_polynomial, equidistant), or give an image_rect "
                                "input (camera/rectified true)");
  if (c.D.size() != n)
    throw std::invalid_argument("camera_info D has " + std::to_string(c.D.size()) + " coefficients; " +
                                c.distortion_model + " takes " + std::to_string(n));
  cv::Matx33d K(c.K.data()), R = cv::Matx33d::eye();
  if (!allZero(c.R)) R = cv::Matx33d(c.R.data());
  const cv::Matx33d Knew(intrinsics_.fx, 0, intrinsics_.cx, 0, intrinsics_.fy, intrinsics_.cy, 0, 0, 1);
  const cv::Size size(c.width, c.height);
  if (c.distortion_model == "equidistant")
    cv::fisheye::initUndistortRectifyMap(K, c.D, R, Knew, size, CV_16SC2, map1_, map2_);
  else
    cv::initUndistortRectifyMap(K, c.D, R, Knew, size, CV_16SC2, map1_, map2_);
}

cv::Mat Rectifier::rectify(const cv::Mat& image) const {
  if (image.cols != calibration_.width || image.rows != calibration_.height)
    throw std::invalid_argument("the image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                ", its camera_info " + std::to_string(calibration_.width) + "x" +
                                std::to_string(calibration_.height));
  if (map1_.empty()) return image;
  cv::Mat out;
  cv::remap(image, out, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

std::string Rectifier::describe() const {
  std::ostringstream os;
  os << calibration_.width << "x" << calibration_.height << ", f " << intrinsics_.fx << "/" << intrinsics_.fy << " px";
  if (input_rectified_) os << ", input rectified (image_rect): P used as it comes";
  else if (undistorts()) os << ", " << calibration_.distortion_model << " distortion undistorted by maps computed once";
  else os << ", no distortion";
  return os.str();
}

std::shared_ptr<const Rectifier> updateRectifier(const std::shared_ptr<const Rectifier>& current,
                                                 const CameraCalibration& c, bool input_rectified,
                                                 std::string* problem) {
  if (current && current->calibration() == c && current->inputRectified() == input_rectified) return current;
  try {
    auto r = std::make_shared<const Rectifier>(c, input_rectified);
    problem->clear();
    return r;
  } catch (const std::invalid_argument& e) {
    *problem = e.what();
    return nullptr;
  }
}

}  // namespace vs_nav_perception
