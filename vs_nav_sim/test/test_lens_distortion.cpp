// The simulated lens puts each scene point where OpenCV's plumb_bob model (that of
// camera_calibration) says a real lens with those coefficients images it.
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "vs_nav_sim/lens_distortion.h"
#include "vs_nav_sim/simulation.h"

using namespace vs_nav_sim;

namespace {

/// The centroid of the bright pixels within `r` px of `around`.
cv::Point2d centroid(const cv::Mat& grey, cv::Point2d around, int r) {
  double sx = 0, sy = 0, s = 0;
  for (int v = static_cast<int>(around.y) - r; v <= around.y + r; ++v)
    for (int u = static_cast<int>(around.x) - r; u <= around.x + r; ++u) {
      if (u < 0 || v < 0 || u >= grey.cols || v >= grey.rows) continue;
      const double w = grey.at<unsigned char>(v, u);
      sx += w * u;
      sy += w * v;
      s += w;
    }
  return s > 0 ? cv::Point2d(sx / s, sy / s) : cv::Point2d(-1, -1);
}

}  // namespace

TEST(LensDistortion, PutsEveryPointWhereThePlumbBobModelImagesIt) {
  const PinholeIntrinsics K = simulatedCamera();  // 640x480, f 554
  const cv::Matx33d Km(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  for (const std::vector<double>& D : {std::vector<double>{-0.28, 0.09, 0.0008, -0.0005, 0.0},  // a USB webcam's barrel
                                       std::vector<double>{0.12, -0.05, 0.0, 0.0, 0.01}}) {   // a pincushion
    const LensDistortion lens(K, D);
    for (const cv::Point2i ideal : {cv::Point2i(320, 240), cv::Point2i(100, 80), cv::Point2i(560, 400),
                                    cv::Point2i(60, 420), cv::Point2i(600, 60), cv::Point2i(320, 30)}) {
      cv::Mat pinhole(K.height, K.width, CV_8UC1, cv::Scalar(0));
      cv::circle(pinhole, ideal, 3, cv::Scalar(255), cv::FILLED);
      const cv::Mat distorted = lens.apply(pinhole);
      std::vector<cv::Point2d> expected;
      cv::projectPoints(std::vector<cv::Point3d>{{(ideal.x - K.cx) / K.fx, (ideal.y - K.cy) / K.fy, 1.0}},
                        cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), Km, D, expected);
      const cv::Point2d seen = centroid(distorted, expected[0], 8);
      EXPECT_LT(cv::norm(seen - expected[0]), 0.35)
          << "k1 " << D[0] << ": the point seen at ideal " << ideal << " is at " << seen << ", the model says "
          << expected[0];
      // and not where the pinhole puts it (the test can tell a lens from none)
      if (cv::norm(cv::Point2d(ideal) - cv::Point2d(K.cx, K.cy)) > 200) {
        EXPECT_GT(cv::norm(cv::Point2d(ideal) - expected[0]), 3.0);
      }
    }
  }
}

TEST(LensDistortion, ALensThatFoldsOverInTheImageIsRefused) {
  EXPECT_THROW(LensDistortion(simulatedCamera(), {-2.0, 0, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(LensDistortion(simulatedCamera(), {-0.2, 0, 0, 0}), std::invalid_argument);
  SimConfig c;
  c.camera.distortion = {-2.0, 0, 0, 0, 0};
  EXPECT_NE(validate(c).find("camera/distortion"), std::string::npos) << validate(c);
  c.camera.distortion = {0.1, 0};
  EXPECT_NE(validate(c).find("camera/distortion"), std::string::npos) << validate(c);
  c.camera.distortion = {-0.28, 0.09, 0.0008, -0.0005, 0.0};
  EXPECT_EQ(validate(c), "");
}
