// The target's life: LOST until detected, TRACKING after a detection (catching up over the
// frames that came meanwhile), ESTIMATED while the poster is out of view, a request for
// detection when it is back in view, LOST without odometry.
#include <gtest/gtest.h>

#include "views.h"
#include "vs_nav_perception/target.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::testing;

namespace {
const std::string kThesis = std::string(VS_NAV_SIM_WORLDS) + "/thesis_experiment.yaml";
}

namespace {

void detectTrackLoseEstimateAndAskAgain(const TargetParams& params) {
  PosterScene scene(kThesis);
  const cv::Mat ref = scene.render(5.0, 0.0, 0.0);
  Quad region;
  scene.corners(5.0, 0.0, 0.0, region);
  LandmarkDetector detector(ref, region, DetectorParams{});
  TargetManager tm(region, params);
  tm.setIntrinsics(scene.K());

  // a path: approach (tracking), a turn left that loses the poster, a turn back
  struct P {
    double x, y, yaw;
  };
  std::vector<P> path;
  for (int k = 0; k < 40; ++k) path.push_back({2.0 + 0.03 * k, 0.0, 0.0});
  for (int k = 1; k <= 25; ++k) path.push_back({3.2, 0.0, 0.06 * k});   // to 1.5 rad: out of view
  for (int k = 24; k >= 0; --k) path.push_back({3.2, 0.0, 0.06 * k});   // back

  int tracking = 0, estimated = 0, asked_in_view = 0;
  double worst_est = 0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const auto& p = path[k];
    const double stamp = 0.1 * k;
    const cv::Mat gray = toGray(scene.render(p.x, p.y, p.yaw));
    // the detector ran on frame 2 and answers two frames later (as it does, off the callback)
    if (k == 4) tm.onDetection(detector.detect(toGray(scene.render(path[2].x, path[2].y, path[2].yaw)), scene.K()), 0.2);
    const TargetOutput o = tm.onFrame(gray, stamp, scene.cameraPose(p.x, p.y, p.yaw));
    if (k < 4) {
      EXPECT_EQ(o.status, TargetStatus::kLost);
      EXPECT_TRUE(o.request_detection);
      continue;
    }
    Quad truth;
    const bool visible = scene.corners(p.x, p.y, p.yaw, truth);
    if (o.status == TargetStatus::kTracking) {
      ++tracking;
      ASSERT_TRUE(visible);
      // a poster 70-95 px wide jitters by a few px in ESM; 4 % of its width
      const double tol = std::max(2.5, 0.04 * (truth[1] - truth[0]).norm());
      for (int c = 0; c < 4; ++c) EXPECT_LT((o.corners[c] - truth[c]).norm(), tol) << "frame " << k;
    } else if (o.status == TargetStatus::kEstimated) {
      ++estimated;
      EXPECT_TRUE(o.plane_known);
      // the estimate matters where the poster is about to come back into view
      bool near_view = visible;
      for (const auto& c : truth) near_view = near_view && c.x() > -100 && c.x() < 740 && c.y() > -100 && c.y() < 580;
      if (near_view)
        for (int c = 0; c < 4; ++c) worst_est = std::max(worst_est, (o.corners[c] - truth[c]).norm());
      if (o.request_detection) ++asked_in_view;
    }
    if (k == 39) {
      EXPECT_EQ(o.status, TargetStatus::kTracking) << o.reason;
    }
  }
  std::printf("tracking %d frames, estimated %d (asked for detection in %d), worst estimated corner %.2f px\n",
              tracking, estimated, asked_in_view, worst_est);
  EXPECT_GT(tracking, 35);
  EXPECT_GT(estimated, 20);
  EXPECT_GT(asked_in_view, 0);
  // perfect odometry: the estimate is as good as the plane estimated from the tracked frames
  EXPECT_LT(worst_est, 10.0);
}

}  // namespace

TEST(TargetManager, DetectTrackLoseEstimateAndAskAgain) { detectTrackLoseEstimateAndAskAgain(TargetParams{}); }

TEST(TargetManager, KnownTargetEstimatesTooWhenLost) {
  // the plane from the poster's size (PnP, §3.5.5.1; navigate.launch's default): the lost
  // poster is estimated from the last tracked frame all the same (it never was: the last
  // frame was only remembered by the homography method's plane estimation)
  TargetParams p;
  p.estimation = EstimationMethod::kKnownTarget;
  p.target_width = 0.558;
  p.target_height = 0.735;
  detectTrackLoseEstimateAndAskAgain(p);
}

TEST(TargetManager, NoOdometryWhileLostMeansLost) {
  PosterScene scene(kThesis);
  const cv::Mat ref = scene.render(5.0, 0.0, 0.0);
  Quad region;
  scene.corners(5.0, 0.0, 0.0, region);
  LandmarkDetector detector(ref, region, DetectorParams{});
  TargetManager tm(region, TargetParams{});
  tm.setIntrinsics(scene.K());
  const cv::Mat g0 = toGray(scene.render(3.0, 0.0, 0.0));
  tm.onDetection(detector.detect(g0, scene.K()), 0.0);
  for (int k = 0; k < 15; ++k)
    tm.onFrame(toGray(scene.render(3.0 + 0.04 * k, 0, 0)), 0.1 * k, scene.cameraPose(3.0 + 0.04 * k, 0, 0));
  // the poster leaves the view and the odometry stops
  const TargetOutput o = tm.onFrame(toGray(scene.render(3.6, 0, 1.5)), 1.6, std::nullopt);
  EXPECT_EQ(o.status, TargetStatus::kLost);
  EXPECT_NE(o.reason.find("odometry"), std::string::npos) << o.reason;
  EXPECT_TRUE(o.corners.empty());
}

TEST(TargetManager, NothingWithoutIntrinsics) {
  Quad region = {Vec2(0, 0), Vec2(10, 0), Vec2(10, 10), Vec2(0, 10)};
  TargetManager tm(region, TargetParams{});
  const TargetOutput o = tm.onFrame(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), 0.0, std::nullopt);
  EXPECT_EQ(o.status, TargetStatus::kLost);
  EXPECT_NE(o.reason.find("intrinsics"), std::string::npos);
}
