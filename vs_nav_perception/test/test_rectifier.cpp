// The rectified view: a real camera's lens (opencv-doc's left*.jpg, calibrated in its
// left_intrinsics.yml) is undone, the simulator's lens is undone, an image_rect input and a
// pinhole are used as they come, and unusable calibrations are refused saying why.
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vs_nav_perception/rectifier.h"
#include "vs_nav_sim/lens_distortion.h"

using namespace vs_nav_perception;

namespace {

const std::string kData = "/usr/share/doc/opencv-doc/examples/data/";

/// opencv-doc's left camera (left_intrinsics.yml): a real webcam's barrel lens.
CameraCalibration leftCamera() {
  CameraCalibration c;
  c.width = 640;
  c.height = 480;
  c.distortion_model = "plumb_bob";
  cv::FileStorage fs(kData + "left_intrinsics.yml", cv::FileStorage::READ);
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  for (int i = 0; i < 9; ++i) c.K[i] = K.at<double>(i / 3, i % 3);
  c.D.assign(D.begin<double>(), D.end<double>());
  c.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.P = {c.K[0], 0, c.K[2], 0, 0, c.K[4], c.K[5], 0, 0, 0, 1, 0};
  return c;
}

/// RMS distance (px) of the board's corners to the homography of its plane fitted to them:
/// a pinhole image of a plane is a homography of it, a lens bends it.
double planeResidual(const cv::Mat& image) {
  const cv::Size board(9, 6);
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(image, board, corners)) return -1;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
  std::vector<cv::Point2f> plane;
  for (int r = 0; r < board.height; ++r)
    for (int k = 0; k < board.width; ++k) plane.emplace_back(static_cast<float>(k), static_cast<float>(r));
  const cv::Mat H = cv::findHomography(plane, corners, 0);
  std::vector<cv::Point2f> fitted;
  cv::perspectiveTransform(plane, fitted, H);
  double s = 0;
  for (std::size_t i = 0; i < corners.size(); ++i) s += std::pow(cv::norm(fitted[i] - corners[i]), 2);
  return std::sqrt(s / corners.size());
}

}  // namespace

TEST(Rectifier, ARealLensIsUndoneSoAPlaneIsAHomographyAgain) {
  const Rectifier rect(leftCamera(), false);
  ASSERT_TRUE(rect.undistorts());
  int boards = 0;
  for (const char* name : {"left01.jpg", "left02.jpg", "left04.jpg", "left12.jpg", "left13.jpg", "left14.jpg"}) {
    const cv::Mat raw = cv::imread(kData + name);
    ASSERT_FALSE(raw.empty()) << "opencv-doc's " << name << " is missing";
    const double bent = planeResidual(raw), straight = planeResidual(rect.rectify(raw));
    if (bent < 0 || straight < 0) continue;  // the board not found in one of them
    ++boards;
    EXPECT_LT(straight, 0.35) << name << ": the rectified board is still bent (raw " << bent << " px)";
    EXPECT_LT(straight, 0.5 * bent) << name;
  }
  EXPECT_GE(boards, 4);
}

TEST(Rectifier, TheSimulatorsLensIsUndoneToItsPinholeView) {
  const vs_nav_sim::PinholeIntrinsics K = vs_nav_sim::simulatedCamera();
  const std::vector<double> D{-0.28, 0.09, 0.0008, -0.0005, 0.0};
  cv::Mat pinhole = cv::imread(kData + "graf1.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(pinhole.empty());
  cv::resize(pinhole, pinhole, cv::Size(K.width, K.height));
  cv::GaussianBlur(pinhole, pinhole, cv::Size(3, 3), 0);  // resampled twice: compare at image scales
  const cv::Mat distorted = vs_nav_sim::LensDistortion(K, D).apply(pinhole);
  CameraCalibration c;
  c.width = K.width;
  c.height = K.height;
  c.distortion_model = "plumb_bob";
  c.D = D;
  c.K = {K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1};
  c.P = {K.fx, 0, K.cx, 0, 0, K.fy, K.cy, 0, 0, 0, 1, 0};
  const Rectifier rect(c, false);
  const cv::Mat back = rect.rectify(distorted);
  const cv::Rect inner(40, 30, K.width - 80, K.height - 60);
  const double rectified_error = cv::mean(cv::abs(back(inner) - pinhole(inner)) + cv::abs(pinhole(inner) - back(inner)))[0];
  const double raw_error = cv::mean(cv::abs(distorted(inner) - pinhole(inner)) + cv::abs(pinhole(inner) - distorted(inner)))[0];
  EXPECT_LT(rectified_error, 6.0) << "raw " << raw_error;
  EXPECT_GT(raw_error, 4 * rectified_error);
  EXPECT_DOUBLE_EQ(rect.intrinsics().fx, K.fx);
}

TEST(Rectifier, AnImageRectInputIsUsedAsItComesWithTheIntrinsicsOfP) {
  CameraCalibration c = leftCamera();
  c.P = {500, 0, 330, 0, 0, 502, 240, 0, 0, 0, 1, 0};  // image_proc's new camera
  const Rectifier rect(c, true);
  EXPECT_FALSE(rect.undistorts());
  EXPECT_DOUBLE_EQ(rect.intrinsics().fx, 500);
  EXPECT_DOUBLE_EQ(rect.intrinsics().fy, 502);
  EXPECT_DOUBLE_EQ(rect.intrinsics().cx, 330);
  EXPECT_DOUBLE_EQ(rect.intrinsics().cy, 240);
  const cv::Mat im(480, 640, CV_8UC1, cv::Scalar(7));
  EXPECT_EQ(rect.rectify(im).data, im.data);
  // a raw input with the same calibration is undistorted into P's view
  const Rectifier raw(c, false);
  EXPECT_TRUE(raw.undistorts());
  EXPECT_DOUBLE_EQ(raw.intrinsics().fx, 500);
}

TEST(Rectifier, APinholeIsUsedAsItComesWithKWhenPIsNotGiven) {
  CameraCalibration c;
  c.width = 640;
  c.height = 480;
  c.distortion_model = "plumb_bob";
  c.D = {0, 0, 0, 0, 0};
  c.K = {554, 0, 319.5, 0, 554, 239.5, 0, 0, 1};
  const Rectifier rect(c, false);
  EXPECT_FALSE(rect.undistorts());
  EXPECT_DOUBLE_EQ(rect.intrinsics().cx, 319.5);
  c.D.clear();
  c.distortion_model.clear();
  EXPECT_FALSE(Rectifier(c, false).undistorts());
  // a fisheye (equidistant) lens is undistorted too
  c.distortion_model = "equidistant";
  c.D = {-0.01, 0.002, 0, 0};
  EXPECT_TRUE(Rectifier(c, false).undistorts());
}

TEST(Rectifier, UnusableCalibrationsAndImagesAreRefusedSayingWhy) {
  const auto why = [](const CameraCalibration& c) -> std::string {
    try {
      Rectifier r(c, false);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  CameraCalibration c = leftCamera();
  c.K = {};
  c.P = {};
  EXPECT_NE(why(c).find("K is all zero"), std::string::npos) << why(c);
  c = leftCamera();
  c.distortion_model = "kannala_brandt";
  EXPECT_NE(why(c).find("'kannala_brandt' is not handled"), std::string::npos) << why(c);
  c = leftCamera();
  c.D.pop_back();
  EXPECT_NE(why(c).find("plumb_bob takes 5"), std::string::npos) << why(c);
  c = leftCamera();
  c.width = 0;
  EXPECT_NE(why(c).find("camera_info"), std::string::npos) << why(c);
  c = leftCamera();
  c.D[0] = std::nan("");
  EXPECT_NE(why(c).find("not finite"), std::string::npos) << why(c);
  const Rectifier rect(leftCamera(), false);
  try {
    rect.rectify(cv::Mat(240, 320, CV_8UC1));
    ADD_FAILURE() << "a 320x240 image passed a 640x480 calibration";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
}
