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

void detectTrackLoseEstimateAndAskAgain(const TargetParams& params, const std::optional<Vec2>& size = std::nullopt) {
  PosterScene scene(kThesis);
  const cv::Mat ref = scene.render(5.0, 0.0, 0.0);
  Quad region;
  scene.corners(5.0, 0.0, 0.0, region);
  LandmarkDetector detector(ref, region, DetectorParams{});
  TargetManager tm(region, params, size);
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
      if (o.request_detection && near_view) ++asked_in_view;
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

TEST(TargetManager, GivenSizeEstimatesTooWhenLost) {
  // the plane from the poster's given size (PnP, §3.5.5.1): the lost poster is estimated
  // from the last tracked frame all the same (it never was: the last frame was only
  // remembered by the homography method's plane estimation)
  detectTrackLoseEstimateAndAskAgain(TargetParams{}, Vec2(0.558, 0.735));
}

TEST(TargetManager, HomographyMethodEstimatesTooWhenLost) {
  TargetParams p;
  p.estimation = EstimationMethod::kHomography;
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

namespace {

/// Tracks the poster from (2.0, 0) to (3.2, 0) facing it (a metre and more of approach,
/// the size given or measured), then returns the manager at t = 4.0 s.
struct Tracked {
  PosterScene scene{kThesis};
  cv::Mat ref;
  Quad region;
  std::unique_ptr<LandmarkDetector> detector;
  std::unique_ptr<TargetManager> tm;
  double t = 0.0;

  explicit Tracked(const TargetParams& p = TargetParams{}) {
    ref = scene.render(5.0, 0.0, 0.0);
    scene.corners(5.0, 0.0, 0.0, region);
    detector = std::make_unique<LandmarkDetector>(ref, region, DetectorParams{});
    tm = std::make_unique<TargetManager>(region, p);
    tm->setIntrinsics(scene.K());
    tm->onDetection(detector->detect(toGray(scene.render(2.0, 0, 0)), scene.K()), 0.0);
    for (int k = 0; k <= 40; ++k, t = 0.1 * k) {
      const double x = 2.0 + 0.03 * k;
      const TargetOutput o = tm->onFrame(toGray(scene.render(x, 0, 0)), t, scene.cameraPose(x, 0, 0));
      EXPECT_EQ(o.status, TargetStatus::kTracking) << o.reason;
    }
  }
  /// A frame of the robot truly at `truth`, with the odometry claiming `believed`.
  TargetOutput frame(const Vec3& truth, const Vec3& believed, cv::Mat* gray_out = nullptr) {
    t += 0.1;
    const cv::Mat gray = toGray(scene.render(truth.x(), truth.y(), truth.z()));
    if (gray_out) *gray_out = gray;
    return tm->onFrame(gray, t, scene.cameraPose(believed.x(), believed.y(), believed.z()));
  }
};

}  // namespace

TEST(TargetManager, WrongEstimateDoesNotBlindTheDetector) {
  // the poster turns out of view and back, but the odometry believes the robot went on
  // turning: the estimate says behind the camera, then out of view, while the poster is in
  // the frame. The detector is asked all the same (at blind_detection_period), its
  // detection wins over the estimate, and the contradiction is said with both.
  for (const double believed_yaw : {M_PI, 1.2}) {
    Tracked r;
    const double x = 3.2;
    for (int k = 1; k <= 10; ++k) r.frame(Vec3(x, 0, 0.15 * k), Vec3(x, 0, 0.15 * k));  // out of view
    int asked = 0, frames = 0;
    cv::Mat gray;
    TargetOutput o;
    for (int k = 0; k < 25; ++k) {  // 2.5 s back in front of the poster, believed elsewhere
      o = r.frame(Vec3(x, 0, 0), Vec3(x, 0, believed_yaw), &gray);
      ASSERT_NE(o.status, TargetStatus::kTracking);
      EXPECT_EQ(o.status, believed_yaw > 2 ? TargetStatus::kBehindCamera : TargetStatus::kEstimated);
      if (o.status == TargetStatus::kEstimated)
        for (const auto& c : o.corners) EXPECT_FALSE(c.x() > 0 && c.x() < 639) << "meant to be out of view";
      asked += o.request_detection;
      ++frames;
    }
    // the blind rate: one request a second (the first at once)
    EXPECT_GE(asked, 2);
    EXPECT_LE(asked, 3);
    EXPECT_GT(o.bearing_sigma, 0.0);
    // a detection on the last frame, then the next frame
    const Detection d = r.detector->detect(gray, r.scene.K());
    ASSERT_TRUE(d.found) << d.reason;
    r.tm->onDetection(d, r.t);
    EXPECT_EQ(o.last_detection_stamp, 0.0);  // the first detection's
    o = r.frame(Vec3(x, 0, 0), Vec3(x, 0, believed_yaw));
    EXPECT_EQ(o.status, TargetStatus::kTracking) << o.reason;
    EXPECT_NEAR(o.last_detection_stamp, r.t - 0.1, 1e-9);
    Quad truth;
    ASSERT_TRUE(r.scene.corners(x, 0, 0, truth));
    for (int c = 0; c < 4; ++c) EXPECT_LT((o.corners[c] - truth[c]).norm(), 3.0);
    ASSERT_EQ(o.events.size(), 1u);
    EXPECT_NE(o.events[0].find("contradicts the estimate"), std::string::npos) << o.events[0];
    EXPECT_NE(o.events[0].find(believed_yaw > 2 ? "behind the camera" : "out of view"), std::string::npos) << o.events[0];
    EXPECT_NE(o.events[0].find("the detection wins"), std::string::npos);
    std::printf("%s\n", o.events[0].c_str());
  }
}

TEST(TargetManager, APartialDetectionCorrectsTheEstimate) {
  // the odometry's heading is 1 rad off since the loss (a bad bridge): the estimate says
  // out of view. A detection on a frame where the poster is half out of view cannot start
  // tracking, but it says where the poster is: the estimate starts again from it, and is
  // right on the next frames (the odometry's error is a constant offset from there on)
  Tracked r;
  const double x = 3.2, bias = 1.0;
  for (int k = 1; k <= 10; ++k) r.frame(Vec3(x, 0, 0.1 * k), Vec3(x, 0, 0.1 * k + bias));
  // truly at 0.52 rad: the poster's left half at the image's right edge
  cv::Mat gray;
  TargetOutput o = r.frame(Vec3(x, 0, 0.52), Vec3(x, 0, 0.52 + bias), &gray);
  Quad truth;
  ASSERT_TRUE(r.scene.corners(x, 0, 0.52, truth));
  ASSERT_TRUE(truth[0].x() < 620 && truth[1].x() > 640) << "meant to be half in view";
  const Detection d = r.detector->detect(gray, r.scene.K());
  ASSERT_TRUE(d.found) << d.reason;
  r.tm->onDetection(d, r.t);
  o = r.frame(Vec3(x, 0, 0.5), Vec3(x, 0, 0.5 + bias));
  ASSERT_NE(o.status, TargetStatus::kTracking);
  EXPECT_NE(o.reason.find("not wholly in view"), std::string::npos) << o.reason;
  ASSERT_EQ(o.events.size(), 1u);
  EXPECT_NE(o.events[0].find("contradicts the estimate"), std::string::npos) << o.events[0];
  for (const double yaw : {0.4, 0.2, 0.0}) {
    o = r.frame(Vec3(x, 0, yaw), Vec3(x, 0, yaw + bias));
    ASSERT_EQ(o.status, TargetStatus::kEstimated) << o.reason;
    ASSERT_TRUE(r.scene.corners(x, 0, yaw, truth));
    for (int c = 0; c < 4; ++c) EXPECT_LT((o.corners[c] - truth[c]).norm(), 6.0) << "yaw " << yaw;
    EXPECT_TRUE(o.request_detection);  // in view by the estimate now: every frame
  }
}

TEST(TargetManager, TheSizeIsMeasuredOnTheApproach) {
  // rendered views, ESM's corners, the exact motion: 1.2 m of approach from 4.4 m measure
  // the 0.558 x 0.735 m poster within a few per cent (ESM's corners drift, the residuals
  // cannot show it: PosterStructureParams::scale_sigma_floor); its plane follows
  Tracked r;
  const PosterSize& s = r.tm->posterSize();
  ASSERT_EQ(s.source(), SizeSource::kMeasured) << s.lastMeasurement().why;
  std::printf("measured %.3f x %.3f m, sigma %.1f %%, %d views over %.2f m\n", s.model()->width(), s.model()->height(),
              100 * s.scaleSigma(), s.lastMeasurement().views, s.lastMeasurement().baseline);
  EXPECT_NEAR(s.model()->width(), 0.558, 0.05 * 0.558);
  EXPECT_NEAR(s.model()->height(), 0.735, 0.05 * 0.735);
  EXPECT_GE(s.scaleSigma(), PosterStructureParams{}.scale_sigma_floor);
  const Plane truth = transformPlane(r.scene.planeInMap(), r.scene.cameraPose(3.2, 0, 0).inverse());
  const Plane p = r.tm->estimator()->planeInCamera(r.scene.cameraPose(3.2, 0, 0));
  EXPECT_NEAR(p.d, truth.d, 0.05 * truth.d);
}

TEST(TargetManager, DetectionOnEveryFrameWhileTheEstimateSaysInView) {
  Tracked r;
  // the poster leaves the view: every frame while the estimate still shows it, then one
  // request a second
  int asked = 0, blind = 0;
  for (int k = 1; k <= 30; ++k) {
    const TargetOutput o = r.frame(Vec3(3.2, 0, 0.1 * k), Vec3(3.2, 0, 0.1 * k));
    bool in_view = o.status == TargetStatus::kEstimated;
    for (const auto& c : o.corners) in_view = in_view && c.x() >= 20 && c.x() <= 619;
    if (!in_view) asked += o.request_detection, ++blind;
  }
  EXPECT_GE(blind, 25);
  EXPECT_GE(asked, 2);
  EXPECT_LE(asked, 3);
  // back in view by the estimate (the detector has not answered yet): every frame
  for (int k = 0; k < 10; ++k) {
    const TargetOutput o = r.frame(Vec3(3.2, 0, 0), Vec3(3.2, 0, 0));
    EXPECT_EQ(o.status, TargetStatus::kEstimated);
    EXPECT_TRUE(o.request_detection);
  }
}

TEST(TargetManager, EstimateDoubtGrowsWithTheDistanceTravelledBlind) {
  Tracked r;
  double last = -1.0;
  for (int k = 1; k <= 30; ++k) {
    const Vec3 p(3.2 - 0.05 * k, 0.05 * k, 1.5);  // backing away sideways, facing away
    const TargetOutput o = r.frame(p, p);
    ASSERT_NE(o.status, TargetStatus::kTracking);
    EXPECT_GE(o.bearing_sigma, last - 1e-9) << "frame " << k;
    EXPECT_GT(o.position_sigma, 0.0);
    last = o.bearing_sigma;
  }
  // 2.1 m of blind path at 2 % and 0.01 rad/m (no covariance given): a degree or two
  EXPECT_GT(last, 0.01);
  EXPECT_LT(last, 0.1);
}
