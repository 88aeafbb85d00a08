// The whole pipeline on analytic scenes (noise off and on), hard inputs and other lasers.
#include <gtest/gtest.h>

#include "vs_nav_obstacles/analytic_scene.h"
#include "vs_nav_obstacles/pipeline.h"

using namespace vs_nav_obstacles;
using namespace vs_nav_obstacles::testing;

namespace {

Extraction run(const Scene& scene, const LaserSpec& L = LaserSpec{}, ExtractorParams p = ExtractorParams{}) {
  ObstacleExtractor ex(p);
  return ex.extract(scanOf(scene, L));
}

/// Spline samples stay within `tol` of the scene's surfaces (noise-free boundary).
void expectSplineOnSurfaces(const Scene& scene, const Obstacle& o, double tol) {
  for (const auto& p : o.spline.sample(20)) EXPECT_LT(scene.distance(p), tol) << p.transpose();
}

void expectWellFormed(const Obstacle& o) {
  EXPECT_TRUE(isConvexFrom(o.convex, Vec2::Zero(), 1e-9));
  for (const auto& v : o.convex) EXPECT_LT(o.spline.project(v).distance, 1e-9);  // passes through every vertex
  EXPECT_GE(o.points.size(), 3u);
  EXPECT_LE(o.first_beam, o.last_beam);
}

LaserSpec noisy() {
  LaserSpec L;
  L.noise = 0.01;
  return L;
}

}  // namespace

TEST(Pipeline, BoxFaceOn) {
  Scene s;
  s.box({2.25, 0.0}, 0.5, 0.8);
  for (const LaserSpec& L : {LaserSpec{}, noisy()}) {
    const auto r = run(s, L);
    ASSERT_EQ(r.status, ScanStatus::kOk);
    ASSERT_EQ(r.obstacles.size(), 1u);
    const auto& o = r.obstacles[0];
    expectWellFormed(o);
    EXPECT_LE(o.convex.size(), 3u);
    expectSplineOnSurfaces(s, o, L.noise > 0 ? 0.04 : 0.005);
    EXPECT_NEAR(o.closest.distance, 2.0, 0.03);
    // along a flat face the closest point is ill-conditioned: noise moves it sideways
    EXPECT_NEAR(o.closest.point.y(), 0.0, L.noise > 0 ? 0.2 : 0.01);
  }
}

TEST(Pipeline, BoxCornerOn) {
  Scene s;
  s.box({2.0 + 0.5 * std::sqrt(0.5), 0.0}, 0.5, 0.5, M_PI / 4);  // nearest corner at (2, 0)
  for (const LaserSpec& L : {LaserSpec{}, noisy()}) {
    const auto r = run(s, L);
    ASSERT_EQ(r.obstacles.size(), 1u);
    const auto& o = r.obstacles[0];
    expectWellFormed(o);
    ASSERT_GE(o.convex.size(), 3u);
    double corner = 1e9;
    for (const auto& v : o.convex) corner = std::min(corner, (v - Vec2(2, 0)).norm());
    EXPECT_LT(corner, L.noise > 0 ? 0.04 : 0.01);
    expectSplineOnSurfaces(s, o, L.noise > 0 ? 0.05 : 0.02);
  }
}

TEST(Pipeline, Circle) {
  Scene s;
  s.circles.push_back({{2.0, 0.5}, 0.3});
  for (const LaserSpec& L : {LaserSpec{}, noisy()}) {
    const auto r = run(s, L);
    ASSERT_EQ(r.obstacles.size(), 1u);
    expectWellFormed(r.obstacles[0]);
    expectSplineOnSurfaces(s, r.obstacles[0], L.noise > 0 ? 0.04 : 0.03);
  }
}

TEST(Pipeline, LShape) {
  Scene s;
  s.polyline({{1.5, 1.2}, {2.5, 1.2}, {2.5, -0.8}});
  const auto r = run(s);
  ASSERT_EQ(r.obstacles.size(), 1u);
  expectWellFormed(r.obstacles[0]);
}

TEST(Pipeline, UOpeningTowardsTheRobotGivesOneConvexChain) {
  Scene s;
  s.polyline({{1.6, 0.7}, {2.6, 0.7}, {2.6, -0.7}, {1.6, -0.7}});
  for (const LaserSpec& L : {LaserSpec{}, noisy()}) {
    const auto r = run(s, L);
    ASSERT_EQ(r.obstacles.size(), 1u);
    const auto& o = r.obstacles[0];
    expectWellFormed(o);
    // the chain bridges the opening: nothing of it inside the U beyond the tips (noise aside)
    for (const auto& p : o.spline.sample(20)) EXPECT_LT(p.x(), 1.6 + 3 * L.noise + 0.02) << p.transpose();
    // while the polygonal chain follows the U into its bottom
    double deepest = 0;
    for (const auto& p : o.polygon) deepest = std::max(deepest, p.x());
    EXPECT_GT(deepest, 2.5);
  }
}

TEST(Pipeline, TwoBoxesMergeWhenCloseAndNotWhenFar) {
  for (double gap : {0.15, 0.8}) {
    Scene s;
    s.box({2.25, 0.4 + gap / 2}, 0.5, 0.8);
    s.box({2.25, -0.4 - gap / 2}, 0.5, 0.8);
    const auto r = run(s);
    ASSERT_EQ(r.obstacles.size(), gap < 0.2 ? 1u : 2u) << gap;
    for (const auto& o : r.obstacles) expectWellFormed(o);
  }
}

TEST(Pipeline, WallWithADoorway) {
  Scene s;
  s.polyline({{3.0, -4.0}, {3.0, -0.45}});
  s.polyline({{3.0, 0.45}, {3.0, 4.0}});
  const auto r = run(s);
  ASSERT_EQ(r.obstacles.size(), 2u);
  // the doorway stays open between the two chains
  EXPECT_LT(r.obstacles[0].convex.back().y(), -0.4);
  EXPECT_GT(r.obstacles[1].convex.front().y(), 0.4);
}

TEST(Pipeline, EmptyRoomAroundTheRobotIsSplitIntoConvexParts) {
  Scene s;
  s.polyline({{-2, -1.5}, {3, -1.5}, {3, 1.5}, {-2, 1.5}});
  const auto r = run(s);
  ASSERT_EQ(r.status, ScanStatus::kOk);
  ASSERT_GE(r.obstacles.size(), 2u);
  for (const auto& o : r.obstacles) {
    expectWellFormed(o);
    expectSplineOnSurfaces(s, o, 0.03);  // a corner may be bevelled by the convex threshold
  }
  // every wall point belongs to some obstacle
  std::size_t pts = 0;
  for (const auto& o : r.obstacles) pts += o.points.size();
  EXPECT_GE(pts, 600u);
}

TEST(Pipeline, SaltAndPepperIsRemovedWithoutSplittingObstacles) {
  Scene s;
  s.box({2.25, 0.8}, 0.5, 0.8);
  s.circles.push_back({{1.5, -1.0}, 0.25});
  s.polyline({{4.5, -4.0}, {4.5, 4.0}});
  const auto clean = run(s);
  for (unsigned seed = 1; seed <= 10; ++seed) {
    LaserSpec L = noisy();
    L.outlier_rate = 0.05;
    L.seed = seed;
    const auto r = run(s, L);
    ASSERT_EQ(r.obstacles.size(), clean.obstacles.size()) << "seed " << seed;
    for (const auto& o : r.obstacles) {
      expectWellFormed(o);
      expectSplineOnSurfaces(s, o, 0.06);
    }
  }
}

TEST(Pipeline, BadScansGiveAStatusAndNoObstacles) {
  ObstacleExtractor ex{ExtractorParams{}};
  Scene s;
  s.box({2.25, 0.0}, 0.5, 0.8);
  const ScanInput good = scanOf(s);
  auto expectBad = [&](ScanInput in, ScanStatus st) {
    const auto r = ex.extract(in);
    EXPECT_EQ(r.status, st) << r.message;
    EXPECT_TRUE(r.obstacles.empty());
    EXPECT_FALSE(r.message.empty());
  };
  ScanInput in = good;
  in.ranges.clear();
  expectBad(in, ScanStatus::kEmpty);
  in = good;
  for (auto& r : in.ranges) r = std::numeric_limits<float>::quiet_NaN();
  expectBad(in, ScanStatus::kNoValidReading);
  in = good;
  for (auto& r : in.ranges) r = std::numeric_limits<float>::infinity();
  in.ranges[100] = 2.0f;
  expectBad(in, ScanStatus::kTooFewReadings);
  in = good;
  in.intensities = 10;
  expectBad(in, ScanStatus::kIntensityMismatch);
  in = good;
  in.angle_increment = 0;
  expectBad(in, ScanStatus::kBadGeometry);
  in = good;
  in.angle_increment = -in.angle_increment;
  expectBad(in, ScanStatus::kBadGeometry);
  in = good;
  in.angle_max += 0.3;
  expectBad(in, ScanStatus::kBadGeometry);
  // and the extractor still works afterwards
  EXPECT_EQ(ex.extract(good).obstacles.size(), 1u);
}

TEST(Pipeline, AnyWidthBeamCountAndRange) {
  Scene s;
  s.box({2.25, 0.0}, 0.5, 0.8);
  s.box({20.0, 5.0}, 4.0, 4.0);  // 18 m away: only the 80 m laser sees it
  // 180 degrees in 361 beams, 80 m (a SICK LMS)
  LaserSpec sick;
  sick.beams = 361;
  sick.angle_increment = M_PI / 360;
  sick.angle_min = -M_PI / 2;
  sick.range_max = 80.0;
  auto r = run(s, sick);
  ASSERT_EQ(r.status, ScanStatus::kOk);
  EXPECT_EQ(r.obstacles.size(), 2u);
  // 270 degrees in 1081 and 1441 beams
  for (int beams : {1081, 1441}) {
    LaserSpec L;
    L.beams = beams;
    L.angle_increment = 1.5 * M_PI / (beams - 1);
    L.angle_min = -0.75 * M_PI;
    r = run(s, L);
    ASSERT_EQ(r.obstacles.size(), 1u) << beams;
    expectWellFormed(r.obstacles[0]);
  }
}

TEST(Pipeline, ParametersAreValidated) {
  ExtractorParams p;
  p.sef_threshold = -1;
  p.min_cluster_points = 0;
  try {
    ObstacleExtractor ex(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sef_threshold"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("min_cluster_points"), std::string::npos);
  }
}

TEST(Pipeline, LaserOffsetInTheBaseFrame) {
  Scene s;
  s.box({2.05, 0.0}, 0.5, 0.8);  // seen from a laser 0.2 m ahead of base_link
  ObstacleExtractor ex{ExtractorParams{}};
  const auto r = ex.extract(scanOf(s), Pose2D{0.2, 0.0, 0.0});
  ASSERT_EQ(r.obstacles.size(), 1u);
  EXPECT_NEAR(r.obstacles[0].closest.distance, 2.0, 0.01);  // from base_link's origin
}
