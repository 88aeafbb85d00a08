// ESM tracking: the direction of ViSP's homography, an approach sequence rendered by the
// simulator (corner RMS against the truth), and the failures that must be reported.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "views.h"
#include "vs_nav_perception/detector.h"
#include "vs_nav_perception/tracker.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::testing;

namespace {
const std::string kThesis = std::string(VS_NAV_SIM_WORLDS) + "/thesis_experiment.yaml";
}  // namespace

TEST(Tracker, HomographyDirectionAndPixelOrder) {
  // a textured patch shifted right by 7 px and down by 3 px: the tracked homography must
  // map (u, v) to (u + 7, v + 3), not (u + 3, v + 7) nor the inverse
  PosterScene scene(kThesis);
  const cv::Mat a = toGray(scene.render(5.0, 0.0, 0.0));
  cv::Mat b;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, 7, 0, 1, 3);
  cv::warpAffine(a, b, M, a.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  Quad region;
  scene.corners(5.0, 0.0, 0.0, region);
  PlanarTracker t(TrackerParams{});
  std::string why;
  ASSERT_TRUE(t.init(a, region, Mat3::Identity(), &why)) << why;
  const TrackResult r = t.track(b);
  ASSERT_TRUE(r.ok) << r.reason;
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.corners[k].x(), region[k].x() + 7, 0.2);
    EXPECT_NEAR(r.corners[k].y(), region[k].y() + 3, 0.2);
  }
  EXPECT_LT(r.residual, 10.0);
}

TEST(Tracker, ApproachSequenceCornerRmsBelowOnePixel) {
  PosterScene scene(kThesis);
  // the goal image is the reference; the robot approaches from 3.6 m to 1.5 m, weaving
  const cv::Mat ref = scene.render(5.0, 0.0, 0.0);
  Quad region;
  scene.corners(5.0, 0.0, 0.0, region);
  PlanarTracker t(TrackerParams{});
  double sq = 0, worst = 0, ms = 0;
  int n = 0;
  for (int k = 0; k <= 70; ++k) {
    const double x = 2.8 + 0.03 * k, y = 0.25 * std::sin(0.08 * k), yaw = -0.12 * std::sin(0.08 * k + 0.5);
    Quad truth;
    ASSERT_TRUE(scene.corners(x, y, yaw, truth));
    const cv::Mat img = toGray(scene.render(x, y, yaw));
    if (k == 0) {
      const Mat3 G = homographyFromCorners(region, truth);
      std::string why;
      ASSERT_TRUE(t.init(img, region, G, &why)) << why;
      continue;
    }
    const TrackResult r = t.track(img);
    ASSERT_TRUE(r.ok) << "frame " << k << ": " << r.reason;
    for (int c = 0; c < 4; ++c) {
      const double e = (r.corners[c] - truth[c]).norm();
      sq += e * e;
      worst = std::max(worst, e);
      ++n;
    }
    ms += r.ms;
  }
  const double rms = std::sqrt(sq / n);
  std::printf("approach: corner RMS %.3f px, worst %.3f px, %.2f ms per frame\n", rms, worst, ms / 70);
  EXPECT_LT(rms, 1.0);
}


TEST(Tracker, ReferenceAnchoredTemplateEndsTheApproachWithoutDrift) {
  // a long approach (poster 4.9 m -> 1.5 m away, weaving): templates re-taken from frames
  // chain their errors; with the reference, the last stretch is tracked against it
  PosterScene scene(kThesis);
  const cv::Mat ref = toGray(scene.render(5.0, 0.0, 0.0));
  Quad region;
  scene.corners(5.0, 0.0, 0.0, region);
  std::vector<cv::Mat> frames;
  std::vector<Quad> truths;
  for (int k = 0; k <= 110; ++k) {
    const double x = 1.55 + 0.03 * k, y = 0.2 * std::sin(0.07 * k), yaw = -0.1 * std::sin(0.07 * k + 0.5);
    Quad truth;
    ASSERT_TRUE(scene.corners(x, y, yaw, truth));
    frames.push_back(toGray(scene.render(x, y, yaw)));
    truths.push_back(truth);
  }
  auto run = [&](bool anchor, bool* anchored_at_end) {
    PlanarTracker t(TrackerParams{});
    if (anchor) t.setReference(ref);
    std::string why;
    EXPECT_TRUE(t.init(frames[0], region, homographyFromCorners(region, truths[0]), &why)) << why;
    double sq = 0;
    int n = 0;
    for (std::size_t k = 1; k < frames.size(); ++k) {
      const TrackResult r = t.track(frames[k]);
      EXPECT_TRUE(r.ok) << "frame " << k << ": " << r.reason;
      if (!r.ok) return 1e9;
      if (k + 10 < frames.size()) continue;  // the last ten frames, near the goal
      for (int c = 0; c < 4; ++c) sq += (r.corners[c] - truths[k][c]).squaredNorm(), ++n;
    }
    *anchored_at_end = t.anchored();
    return std::sqrt(sq / n);
  };
  bool a_frames = true, a_ref = false;
  const double rms_frames = run(false, &a_frames), rms_ref = run(true, &a_ref);
  std::printf("end of a long approach: corner RMS %.3f px with frame templates, %.3f px anchored to the reference\n",
              rms_frames, rms_ref);
  EXPECT_FALSE(a_frames);
  EXPECT_TRUE(a_ref);
  EXPECT_LT(rms_ref, 0.5);
  EXPECT_LT(rms_ref, rms_frames);
}

TEST(Tracker, ReportsFailures) {
  PosterScene scene(kThesis);
  const cv::Mat a = toGray(scene.render(5.0, 0.0, 0.0));
  Quad region;
  scene.corners(5.0, 0.0, 0.0, region);
  PlanarTracker t(TrackerParams{});
  std::string why;
  ASSERT_TRUE(t.init(a, region, Mat3::Identity(), &why));
  // the camera turned away: another part of the room
  const TrackResult away = t.track(toGray(scene.render(5.0, 0.0, 1.2)));
  EXPECT_FALSE(away.ok);
  EXPECT_FALSE(away.reason.empty());
  EXPECT_FALSE(t.initialised());
  // a region not wholly in view cannot start tracking
  Quad shifted = region;
  for (auto& c : shifted) c.x() += 400;
  EXPECT_FALSE(t.init(a, shifted, Mat3::Identity(), &why));
  EXPECT_NE(why.find("view"), std::string::npos) << why;
  // the image size changes mid-stream
  ASSERT_TRUE(t.init(a, region, Mat3::Identity(), &why));
  cv::Mat small;
  cv::resize(a, small, cv::Size(320, 240));
  const TrackResult r = t.track(small);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("size"), std::string::npos);
}
