// ESM alignment (esm.h): known homographies recovered from a perturbed start, the lighting's
// gain and bias, a poster far smaller than its template, a passer-by in front, a real
// photograph pair (opencv-doc's graf1 -> graf3 and its H1to3p), and the refusals.
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "wall_views.h"
#include "vs_nav_perception/esm.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::testing;

namespace {

cv::Mat graf1() {
  const cv::Mat g = cv::imread(openCvDocData() + "/graf1.png", cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(g.empty()) << "opencv-doc's graf1.png is missing";
  return g;
}

Quad box(double x0, double y0, double x1, double y1) { return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)}; }

double worstCorner(const Mat3& A, const Mat3& B, const Quad& q) {
  double worst = 0;
  for (const auto& c : q) worst = std::max(worst, (transfer(A, c) - transfer(B, c)).norm());
  return worst;
}

cv::Mat warp(const cv::Mat& src, const Mat3& H, cv::Size size) {
  cv::Mat Hcv(3, 3, CV_64F), out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Hcv.at<double>(i, j) = H(i, j);
  cv::warpPerspective(src, out, Hcv, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

/// A perspective view: scale s about the region's centre, a turn, a slant and a shift.
Mat3 view(double s, double turn, double slant, double dx, double dy) {
  Mat3 H;
  H << s * std::cos(turn), -s * std::sin(turn), dx, s * std::sin(turn), s * std::cos(turn), dy, slant, 0, 1;
  return H;
}

Mat3 shifted(const Mat3& H, double dx, double dy) {
  Mat3 T = Mat3::Identity();
  T(0, 2) = dx, T(1, 2) = dy;
  return T * H;
}

}  // namespace

TEST(Esm, RecoversAKnownHomographyFromAPerturbedStart) {
  const cv::Mat g = graf1();
  ASSERT_FALSE(g.empty());
  const Quad region = box(250, 200, 550, 440);
  EsmTemplate t;
  std::string why;
  ASSERT_TRUE(t.build(g, region, 3000, 6, &why)) << why;
  const Mat3 truth = view(0.8, 0.1, 0.0004, 60, -20);
  const cv::Mat image = warp(g, truth, cv::Size(640, 480));
  const EsmResult r = t.align(image, shifted(truth, 7, -5), EsmParams{});
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_TRUE(r.converged);
  EXPECT_LT(worstCorner(r.H, truth, region), 0.1);
  EXPECT_LT(r.residual, 5.0);
  EXPECT_GT(r.visible, 0.99);
}

TEST(Esm, EstimatesTheLightingsGainAndBias) {
  const cv::Mat g = graf1();
  ASSERT_FALSE(g.empty());
  const Quad region = box(250, 200, 550, 440);
  EsmTemplate t;
  ASSERT_TRUE(t.build(g, region, 3000, 6));
  const Mat3 truth = view(0.9, -0.05, -0.0002, 30, 10);
  cv::Mat image;
  warp(g, truth, cv::Size(640, 480)).convertTo(image, CV_8U, 0.6, 40);  // darker, lifted: auto-exposure
  EsmParams p;
  const EsmResult lit = t.align(image, shifted(truth, -4, 3), p);
  ASSERT_TRUE(lit.ok) << lit.reason;
  EXPECT_NEAR(lit.gain, 0.6, 0.02);
  EXPECT_NEAR(lit.bias, 40, 3);
  EXPECT_LT(worstCorner(lit.H, truth, region), 0.15);
  EXPECT_LT(lit.residual, 4.0);
  // without the lighting model the same image leaves a large residual (and would read as lost)
  p.photometric = false;
  const EsmResult plain = t.align(image, shifted(truth, -4, 3), p);
  EXPECT_GT(plain.residual, 4 * lit.residual);
}

TEST(Esm, APosterFarSmallerThanItsTemplateUsesThePyramid) {
  // taken at the goal (300 px wide), seen from far away (~75 px)
  const cv::Mat g = graf1();
  ASSERT_FALSE(g.empty());
  const Quad region = box(250, 200, 550, 440);
  EsmTemplate t;
  ASSERT_TRUE(t.build(g, region, 3000, 6));
  EXPECT_GT(t.samples(2), 1000);
  cv::Mat small;
  cv::GaussianBlur(g, small, cv::Size(0, 0), 1.5);  // the optics' blur of a distant view
  const Mat3 truth = view(0.25, 0.05, 0.0001, 240, 150);
  const cv::Mat image = warp(small, truth, cv::Size(640, 480));
  const EsmResult r = t.align(image, shifted(truth, 2, 2), EsmParams{});
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LT(worstCorner(r.H, truth, region), 0.2);
}

TEST(Esm, APasserByInFrontIsDownWeighted) {
  const cv::Mat g = graf1();
  ASSERT_FALSE(g.empty());
  const Quad region = box(250, 200, 550, 440);
  EsmTemplate t;
  ASSERT_TRUE(t.build(g, region, 3000, 6));
  const Mat3 truth = view(0.85, 0.0, 0.0003, 40, 0);
  cv::Mat image = warp(g, truth, cv::Size(640, 480));
  // a dark figure over a fifth of the poster
  const Vec2 a = transfer(truth, Vec2(260, 210)), b = transfer(truth, Vec2(320, 430));
  cv::rectangle(image, cv::Point(int(a.x()), int(a.y())), cv::Point(int(b.x()), int(b.y())), cv::Scalar(15), cv::FILLED);
  EsmParams p;
  const EsmResult robust = t.align(image, shifted(truth, 5, 4), p);
  ASSERT_TRUE(robust.ok) << robust.reason;
  p.huber = 0;
  const EsmResult plain = t.align(image, shifted(truth, 5, 4), p);
  ASSERT_TRUE(plain.ok) << plain.reason;
  const double e_robust = worstCorner(robust.H, truth, region), e_plain = worstCorner(plain.H, truth, region);
  std::printf("occluded fifth: worst corner %.3f px robust, %.3f px plain least squares\n", e_robust, e_plain);
  EXPECT_LT(e_robust, 0.3);
  EXPECT_LT(e_robust, e_plain);
}

TEST(Esm, RealPhotographsGraf1ToGraf3) {
  // two photographs of a wall 40 deg apart, with the homography opencv-doc ships (H1to3p)
  const cv::Mat g1 = graf1();
  const cv::Mat g3 = cv::imread(openCvDocData() + "/graf3.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(g1.empty() || g3.empty());
  std::ifstream f(openCvDocData() + "/H1to3p.xml");
  ASSERT_TRUE(f.good());
  cv::FileStorage fs(openCvDocData() + "/H1to3p.xml", cv::FileStorage::READ);
  cv::Mat Hcv;
  fs.getFirstTopLevelNode() >> Hcv;
  ASSERT_EQ(Hcv.rows, 3);
  Mat3 truth;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) truth(i, j) = Hcv.at<double>(i, j);
  const Quad region = box(300, 220, 500, 420);
  EsmTemplate t;
  ASSERT_TRUE(t.build(g1, region, 3000, 6));
  const EsmResult r = t.align(g3, shifted(truth, 6, -4), EsmParams{});
  ASSERT_TRUE(r.ok) << r.reason;
  const double e = worstCorner(r.H, truth, region);
  std::printf("graf1 -> graf3: worst corner %.3f px from H1to3p after ESM (start 7.2 px off)\n", e);
  EXPECT_LT(e, 1.5);  // H1to3p itself is known to about a pixel
}

TEST(Esm, RefusesWhatItCannotAlign) {
  const cv::Mat g = graf1();
  ASSERT_FALSE(g.empty());
  EsmTemplate t;
  std::string why;
  EXPECT_FALSE(t.build(cv::Mat(), box(0, 0, 50, 50), 3000, 3, &why));
  EXPECT_FALSE(t.build(g, box(700, 500, 900, 700), 3000, 3, &why));
  EXPECT_NE(why.find("leaves the image"), std::string::npos) << why;
  EXPECT_FALSE(t.build(g, {Vec2(0, 0), Vec2(50, 50), Vec2(50, 0), Vec2(0, 50)}, 3000, 3, &why));
  EXPECT_FALSE(t.align(g, Mat3::Identity(), EsmParams{}).ok);  // no template
  ASSERT_TRUE(t.build(g, box(250, 200, 550, 440), 3000, 3));
  Mat3 behind = Mat3::Identity();
  behind(2, 2) = -1;
  EXPECT_NE(t.align(g, behind, EsmParams{}).reason.find("behind"), std::string::npos);
  EXPECT_NE(t.align(g, shifted(Mat3::Identity(), 3000, 0), EsmParams{}).reason.find("outside"), std::string::npos);
  // a blank template: no texture to align
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(t.build(blank, box(200, 150, 400, 300), 3000, 3, &why));
  EXPECT_NE(why.find("texture"), std::string::npos) << why;
  EXPECT_TRUE(validate(EsmParams{}).empty());
  EsmParams bad;
  bad.levels = 0;
  EXPECT_NE(validate(bad).find("levels"), std::string::npos);
}
