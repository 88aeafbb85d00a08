#include "vs_nav_sim/lens_distortion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace vs_nav_sim {

bool hasDistortion(const std::vector<double>& D) {
  return std::any_of(D.begin(), D.end(), [](double v) { return v != 0.0; });
}

LensDistortion::LensDistortion(const PinholeIntrinsics& K, const std::vector<double>& D) {
  if (D.size() != 5) throw std::invalid_argument("camera/distortion must be 5 numbers (plumb_bob k1 k2 p1 p2 k3)");
  for (double d : D)
    if (!std::isfinite(d)) throw std::invalid_argument("camera/distortion must be finite");
  const cv::Matx33d Km(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  // every pixel of the distorted image, undistorted to the pinhole render's pixel it sees
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<std::size_t>(K.width) * K.height);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) pixels.emplace_back(u, v);
  std::vector<cv::Point2d> ideal;
  cv::undistortPoints(pixels, ideal, Km, D, cv::noArray(), Km,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  // the iteration must have found the ray: back through the lens it lands on the pixel
  std::vector<cv::Point3d> rays;
  rays.reserve(ideal.size());
  for (const auto& p : ideal) rays.emplace_back((p.x - K.cx) / K.fx, (p.y - K.cy) / K.fy, 1.0);
  std::vector<cv::Point2d> back;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), Km, D, back);
  cv::Mat mapx(K.height, K.width, CV_32F), mapy(K.height, K.width, CV_32F);
  std::size_t folded = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const bool ok = std::hypot(back[i].x - pixels[i].x, back[i].y - pixels[i].y) < 0.01;
    if (!ok) ++folded;
    const int u = static_cast<int>(pixels[i].x), v = static_cast<int>(pixels[i].y);
    mapx.at<float>(v, u) = ok ? static_cast<float>(ideal[i].x) : -1e4f;
    mapy.at<float>(v, u) = ok ? static_cast<float>(ideal[i].y) : -1e4f;
  }
  // a real lens is invertible over its image; a few unreached pixels at the very corners are
  // tolerated (black), a fold inside the image is a wrong model
  if (folded > pixels.size() / 100)
    throw std::invalid_argument("camera/distortion folds over inside the image (" + std::to_string(folded) +
                                " pixels not invertible): not a lens");
  cv::convertMaps(mapx, mapy, map1_, map2_, CV_16SC2);
}

cv::Mat LensDistortion::apply(const cv::Mat& pinhole) const {
  cv::Mat out;
  cv::remap(pinhole, out, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return out;
}

}  // namespace vs_nav_sim
