// The stereo legs on a real pair with true disparity (Middlebury "aloe", Debian's opencv-doc)
// and on a rendered pair against ray-cast depth.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "vs_nav_perception/stereo_features.h"

#include "stereo_fixtures.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::test;

TEST(StereoMatching, RealPairWithTrueDisparity) {
  // Middlebury "aloe" (opencv-doc), half size: the stereo legs' disparities against the
  // true disparity map (0 = unknown)
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data/";
  cv::Mat L = cv::imread(dir + "aloeL.jpg", cv::IMREAD_GRAYSCALE), R = cv::imread(dir + "aloeR.jpg", cv::IMREAD_GRAYSCALE),
          GT = cv::imread(dir + "aloeGT.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(L.empty() || R.empty() || GT.empty()) << "opencv-doc's aloe pair is missing";
  cv::pyrDown(L, L);
  cv::pyrDown(R, R);
  StereoOdometryParams p;
  p.max_disparity = 120;
  p.stereo_levels = 5;
  const auto pts = detectBucketed(L, p);
  std::vector<cv::Point2f> right;
  const auto kept = matchStereo(L, R, pts, p, 60.0f, right);
  int known = 0, within1 = 0;
  std::vector<double> errors;
  for (int i : kept) {
    const auto& q = pts[static_cast<std::size_t>(i)];
    const int u = static_cast<int>(std::lround(2 * q.x)), v = static_cast<int>(std::lround(2 * q.y));
    if (u < 0 || v < 0 || u >= GT.cols || v >= GT.rows || GT.at<uchar>(v, u) == 0) continue;
    const double truth = GT.at<uchar>(v, u) / 2.0, d = q.x - right[static_cast<std::size_t>(i)].x;
    ++known;
    errors.push_back(std::abs(d - truth));
    within1 += std::abs(d - truth) <= 1.0;
  }
  ASSERT_GT(known, 100);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  std::printf("aloe: %zu features, %zu matched, %d with truth, median error %.3f px, %.1f %% within 1 px\n", pts.size(),
              kept.size(), known, errors[errors.size() / 2], 100.0 * within1 / known);
  EXPECT_GT(kept.size(), 0.4 * pts.size());  // occlusions, and disparities of 21-105 px from one start
  EXPECT_LT(errors[errors.size() / 2], 0.5);
  EXPECT_GT(within1, 0.85 * known);
}

TEST(StereoMatching, RenderedPairAgainstRayCastDepth) {
  // the simulator's pair: the stereo legs' disparities against the ray-cast truth
  StereoRig rig;
  StereoOdometryParams p;
  int n = 0, within = 0;
  std::vector<double> errors, signed_err;
  for (const Pose2 q : {Pose2{0.0, 0.1, 0.0}, Pose2{1.0, 0.0, 0.6}, Pose2{2.0, -1.0, -0.8}}) {
    cv::Mat l, r;
    rig.render(q.x, q.y, q.yaw, l, r);
    const auto pts = detectBucketed(l, p);
    std::vector<cv::Point2f> right;
    const auto kept = matchStereo(l, r, pts, p, 20.0f, right);
    for (int i : kept) {
      const auto& m = pts[static_cast<std::size_t>(i)];
      const double truth = rig.trueDisparity(q.x, q.y, q.yaw, Vec2(m.x, m.y));
      if (truth < 0) continue;
      const double e = (m.x - right[static_cast<std::size_t>(i)].x) - truth;
      ++n;
      errors.push_back(std::abs(e));
      signed_err.push_back(e);
      within += std::abs(e) < 0.5;
    }
  }
  ASSERT_GT(n, 200);
  std::sort(errors.begin(), errors.end());
  std::sort(signed_err.begin(), signed_err.end());
  std::printf("rendered: %d matches, |error| median %.3f px, p90 %.3f px, signed median %.3f px, %.1f %% within 0.5 px\n", n,
              errors[errors.size() / 2], errors[errors.size() * 9 / 10], signed_err[signed_err.size() / 2], 100.0 * within / n);
  EXPECT_LT(errors[errors.size() / 2], 0.1);
  EXPECT_GT(within, 0.9 * n);
}
