// Plane structure from homographies and measured motion (3.30), homography recovery
// (3.31), the known-target variant, and the plane behind the camera.
#include <random>

#include <gtest/gtest.h>

#include "views.h"
#include "vs_nav_perception/estimation.h"
#include "vs_nav_sim/odometry.h"
#include "vs_nav_sim/unicycle.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::testing;

namespace {

const std::string kThesis = std::string(VS_NAV_SIM_WORLDS) + "/thesis_experiment.yaml";

/// The true reference -> current homography for robot poses (the reference at the goal).
struct Truth {
  PosterScene scene{kThesis};
  Pose3 T_ref = scene.cameraPose(5.0, 0.0, 0.0);
  Plane plane_ref = transformPlane(scene.planeInMap(), T_ref.inverse());
  Mat3 G(double x, double y, double yaw) {
    const Pose3 T_cur_ref = scene.cameraPose(x, y, yaw).inverse() * T_ref;
    Mat3 g = scene.K().K() * planarHomography(T_cur_ref, plane_ref) * scene.K().Kinv();
    return g / g(2, 2);
  }
  Quad region() {
    Quad q;
    scene.corners(5.0, 0.0, 0.0, q);
    return q;
  }
};

Truth& truth() {
  static Truth t;
  return t;
}

}  // namespace

TEST(Estimation, PlaneTransformAndHomographyAgreeWithProjection) {
  auto& t = truth();
  Quad region = t.region(), cur;
  ASSERT_TRUE(t.scene.corners(3.0, 0.5, 0.2, cur));
  const Mat3 G = t.G(3.0, 0.5, 0.2);
  for (int k = 0; k < 4; ++k) EXPECT_LT((transfer(G, region[k]) - cur[k]).norm(), 1e-6);
}

TEST(Estimation, DecompositionWithMeasuredMotionGivesThePlane) {
  auto& t = truth();
  const Pose3 T1 = t.scene.cameraPose(3.0, 0.2, 0.05), T2 = t.scene.cameraPose(3.5, -0.1, -0.1);
  const Plane p1 = transformPlane(t.scene.planeInMap(), T1.inverse());
  const Pose3 T_2_1 = T2.inverse() * T1;
  const Mat3 H = planarHomography(T_2_1, p1);
  const auto est = planeFromHomography(H / H(1, 1), T_2_1, 0.1, 0.2);
  ASSERT_TRUE(est);
  EXPECT_LT((est->n - p1.n).norm(), 1e-9);
  EXPECT_NEAR(est->d, p1.d, 1e-9);
}

TEST(Estimation, LeastSquaresWithMeasuredMotionGivesThePlane) {
  auto& t = truth();
  const Pose3 T1 = t.scene.cameraPose(3.0, 0.2, 0.05), T2 = t.scene.cameraPose(3.3, -0.1, -0.1);
  const Plane p1 = transformPlane(t.scene.planeInMap(), T1.inverse());
  const Pose3 T_2_1 = T2.inverse() * T1;
  const Mat3 H = planarHomography(T_2_1, p1) * 3.7;  // any scale
  for (bool vertical : {true, false}) {
    const auto est = planeFromMotion(H, T_2_1, vertical);
    ASSERT_TRUE(est);
    EXPECT_LT((est->n - p1.n).norm(), 1e-9);
    EXPECT_NEAR(est->d, p1.d, 1e-9);
  }
  EXPECT_FALSE(planeFromMotion(H, Pose3::Identity(), true));  // no motion, no scale
}

TEST(Estimation, ExactOdometryRecoversTheTrueHomographyTo1e6) {
  auto& t = truth();
  for (PlaneFrom how : {PlaneFrom::kMotion, PlaneFrom::kDecomposition}) {
  EstimatorParams ep;
  ep.plane_from = how;
  TargetEstimator e(t.scene.K(), ep);
  // tracked while approaching, then a detour with the poster out of view
  for (int k = 0; k <= 30; ++k) {
    const double x = 2.0 + 0.05 * k, y = 0.1 * std::sin(0.2 * k), yaw = 0.05 * std::cos(0.2 * k);
    e.addTrackedFrame(t.G(x, y, yaw), t.scene.cameraPose(x, y, yaw));
  }
  ASSERT_TRUE(e.planeKnown());
  EXPECT_GT(e.estimates(), 3);
  // the poster out of view (60 degrees off the camera's axis) but in front
  for (const auto& p : {std::array<double, 3>{3.8, 1.5, 0.52}, {4.2, -1.2, -0.47}, {4.5, 0.2, 0.77}}) {
    const auto pred = e.predict(t.scene.cameraPose(p[0], p[1], p[2]), t.region());
    ASSERT_TRUE(pred.valid);
    EXPECT_FALSE(pred.behind);
    Mat3 Gt = t.G(p[0], p[1], p[2]);
    EXPECT_LT((pred.G / pred.G.norm() - Gt / Gt.norm()).norm(), 1e-6);
  }
  }
}

TEST(Estimation, DriftingOdometryOnATwoMetreDetour) {
  // the simulator's wheel odometry (default drift) integrates the detour; the predicted
  // corners are as far from the truth as projecting with the drifted pose implies
  auto& t = truth();
  TargetEstimator e(t.scene.K(), EstimatorParams{});
  vs_nav_sim::WheelOdometry odo(vs_nav_sim::OdometryModel{}, 11);
  vs_nav_sim::Pose2D truth_pose{2.0, 0.0, 0.0};
  const vs_nav_sim::Pose2D odo0 = truth_pose;
  auto odoPose = [&]() {  // odometry in map, anchored at the start
    const auto& o = odo.pose();
    return vs_nav_sim::compose(odo0, o);
  };
  auto step = [&](double v, double w, double dt) {
    truth_pose = vs_nav_sim::unicycleStep(truth_pose, v, w, dt);
    odo.update(v * dt, w * dt);
  };
  // approach 1.2 m tracking
  for (int k = 0; k < 40; ++k) {
    step(0.3, 0.0, 0.1);
    const auto o = odoPose();
    e.addTrackedFrame(t.G(truth_pose.x, truth_pose.y, truth_pose.theta), t.scene.cameraPose(o.x, o.y, o.theta));
  }
  ASSERT_TRUE(e.planeKnown());
  // 2 m detour: turn left, drive, turn back towards the poster
  for (int k = 0; k < 20; ++k) step(0.25, 0.6, 0.1);
  for (int k = 0; k < 30; ++k) step(0.3, -0.4, 0.1);
  const auto o = odoPose();
  const auto pred = e.predict(t.scene.cameraPose(o.x, o.y, o.theta), t.region());
  ASSERT_TRUE(pred.valid);
  Quad real;
  ASSERT_TRUE(t.scene.corners(truth_pose.x, truth_pose.y, truth_pose.theta, real));
  // what the drift alone implies: the truth seen from the odometry's pose
  Quad implied;
  ASSERT_TRUE(t.scene.corners(o.x, o.y, o.theta, implied));
  double err = 0, drift = 0;
  for (int k = 0; k < 4; ++k) {
    err = std::max(err, (pred.corners[k] - real[k]).norm());
    drift = std::max(drift, (implied[k] - real[k]).norm());
  }
  std::printf("detour: odometry off by %.3f m; predicted corners off by %.1f px, the drift implies %.1f px\n",
              std::hypot(o.x - truth_pose.x, o.y - truth_pose.y), err, drift);
  EXPECT_LT(err, 1.3 * drift + 3.0);
}

TEST(Estimation, KnownTargetPlaneFromPnP) {
  auto& t = truth();
  Quad c;
  ASSERT_TRUE(t.scene.corners(3.5, 0.4, 0.1, c));
  const auto p = planeFromModel(c, t.scene.K(), PosterModel::rectangle(0.558, 0.735));
  ASSERT_TRUE(p);
  const Plane truth_plane = transformPlane(t.scene.planeInMap(), t.scene.cameraPose(3.5, 0.4, 0.1).inverse());
  EXPECT_LT((p->n - truth_plane.n).norm(), 1e-3);
  EXPECT_NEAR(p->d, truth_plane.d, 1e-3);
}

TEST(Estimation, KnownTargetPlaneIsVerticalWithNoisyCorners) {
  // half-pixel corner noise at 2.5 m tilts an unconstrained PnP normal by degrees; the level
  // camera / vertical poster prior keeps it horizontal, and the distance within 3 %
  auto& t = truth();
  Quad c;
  ASSERT_TRUE(t.scene.corners(2.5, -0.3, 0.05, c));
  const Plane truth_plane = transformPlane(t.scene.planeInMap(), t.scene.cameraPose(2.5, -0.3, 0.05).inverse());
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 0.5);
  double mean_angle = 0;
  for (int k = 0; k < 20; ++k) {
    Quad q = c;
    for (auto& m : q) m += Vec2(N(rng), N(rng));
    const auto p = planeFromModel(q, t.scene.K(), PosterModel::rectangle(0.558, 0.735));
    ASSERT_TRUE(p);
    EXPECT_EQ(p->n.y(), 0.0);
    EXPECT_NEAR(p->d, truth_plane.d, 0.03 * truth_plane.d);
    // the normal's azimuth stays poorly observed (a target of a few degrees)
    const double a = std::acos(std::min(1.0, p->n.dot(truth_plane.n)));
    EXPECT_LT(a, 0.3);
    mean_angle += a / 20;
  }
  EXPECT_LT(mean_angle, 0.12);
}

TEST(Estimation, PlaneBehindTheCameraIsSaid) {
  auto& t = truth();
  TargetEstimator e(t.scene.K(), EstimatorParams{});
  for (int k = 0; k <= 20; ++k) e.addTrackedFrame(t.G(2.0 + 0.05 * k, 0, 0), t.scene.cameraPose(2.0 + 0.05 * k, 0, 0));
  // past the poster's wall plane? no: turned round, the poster is behind the camera
  const auto pred = e.predict(t.scene.cameraPose(4.0, 0.0, M_PI), t.region());
  ASSERT_TRUE(pred.valid);
  EXPECT_TRUE(pred.behind);
  TargetEstimator empty(t.scene.K(), EstimatorParams{});
  EXPECT_FALSE(empty.predict(Pose3::Identity(), t.region()).valid);
}
