// ESM tracking: the direction of ViSP's homography, an approach sequence rendered by the
// simulator (corner RMS against the truth), and the failures that must be reported.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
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

TEST(Tracker, ApproachSequenceCornerRmsBelowHalfAPixel) {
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
  EXPECT_LT(rms, 0.5);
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
  EXPECT_LT(rms_ref, 0.25);
  EXPECT_LT(rms_ref, rms_frames);
}

namespace {

/// Centroids of the bright blobs of a frame (the printed dots of ViSP's mire-2 target).
std::vector<Vec2> brightBlobs(const cv::Mat& gray) {
  cv::Mat bw, labels, stats, centroids;
  cv::threshold(gray, bw, 200, 255, cv::THRESH_BINARY);
  const int n = cv::connectedComponentsWithStats(bw, labels, stats, centroids);
  std::vector<Vec2> out;
  for (int k = 1; k < n; ++k)
    if (stats.at<int>(k, cv::CC_STAT_AREA) >= 60) out.emplace_back(centroids.at<double>(k, 0), centroids.at<double>(k, 1));
  return out;
}

}  // namespace

TEST(Tracker, RealSequenceFollowsThePrintedDots) {
  // ViSP's mire-2 (visp-images-data): 500 frames of a real camera moving over a box whose top
  // carries printed dots, among clutter. The box top is tracked from the first frame (frame
  // templates, no reference); each frame the dots found independently (bright blobs) must lie
  // where the tracked homography puts the first frame's dots
  const std::string dir = "/usr/share/visp-images-data/ViSP-images/mire-2/";
  auto frame = [&](int k) {
    char name[32];
    std::snprintf(name, sizeof name, "image.%04d.pgm", k);
    return cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
  };
  const cv::Mat first = frame(1);
  ASSERT_FALSE(first.empty()) << "visp-images-data's mire-2 sequence is missing";
  const Quad face = {Vec2(72, 165), Vec2(225, 153), Vec2(255, 255), Vec2(82, 278)};  // inside the box top
  std::vector<Vec2> dots;
  for (const auto& b : brightBlobs(first)) {
    const Quad small_face = {Vec2(78, 160), Vec2(230, 150), Vec2(260, 258), Vec2(85, 275)};
    // the dots of the face: inside it (the blobs elsewhere are the clutter's)
    bool inside = true;
    for (int e = 0; e < 4; ++e) {
      const Vec2 a = small_face[e], c = small_face[(e + 1) % 4];
      inside = inside && (c - a).x() * (b - a).y() - (c - a).y() * (b - a).x() > 0;
    }
    if (inside) dots.push_back(b);
  }
  ASSERT_EQ(dots.size(), 5u);  // four small and the large one
  PlanarTracker t(TrackerParams{});
  std::string why;
  ASSERT_TRUE(t.init(first, face, Mat3::Identity(), &why)) << why;
  std::vector<double> err, ms;
  int frames = 0;
  for (int k = 2; k <= 500; ++k) {
    const cv::Mat img = frame(k);
    ASSERT_FALSE(img.empty()) << k;
    const TrackResult r = t.track(img);
    ASSERT_TRUE(r.ok) << "frame " << k << ": " << r.reason;
    ++frames;
    ms.push_back(r.ms);
    const auto blobs = brightBlobs(img);
    for (const auto& d : dots) {
      const Vec2 p = transfer(r.G, d);
      double best = 1e9;
      for (const auto& b : blobs) best = std::min(best, (b - p).norm());
      if (best < 5) err.push_back(best);  // (a dot leaving the image or merged by glare has no blob)
    }
  }
  std::sort(err.begin(), err.end());
  std::sort(ms.begin(), ms.end());
  const double median = err[err.size() / 2], p95 = err[err.size() * 95 / 100];
  std::printf("mire-2: %d frames tracked, %zu dot sightings, predicted vs found median %.2f px, p95 %.2f px; %.2f ms a frame\n",
              frames, err.size(), median, p95, ms[ms.size() / 2]);
  EXPECT_GT(err.size(), 0.9 * 5 * frames);
  EXPECT_LT(median, 0.5);
  EXPECT_LT(p95, 1.5);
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
