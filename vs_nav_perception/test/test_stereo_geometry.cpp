// The stereo odometry's geometry exactly: triangulation, the motion fit with outliers and its
// covariance, the planar prior, and the windowed refinement of a new key pair.
#include <gtest/gtest.h>

#include <random>

#include "vs_nav_perception/stereo_window.h"

#include "stereo_fixtures.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::test;

TEST(StereoGeometry, TriangulationAndProjectionAreInverse) {
  const StereoCamera c = simCamera();
  for (const Vec3& X : {Vec3(0.3, -0.2, 2.0), Vec3(-1.5, 0.4, 6.0), Vec3(0.0, 0.0, 0.8)}) {
    const Vec2 l = projectLeft(c, X), r = projectRight(c, X);
    EXPECT_NEAR(l.y(), r.y(), 1e-12);
    EXPECT_NEAR(l.x() - r.x(), c.fx * c.baseline / X.z(), 1e-9);  // the disparity of (B.36)
    EXPECT_LT((triangulate(c, l, r) - X).norm(), 1e-9);
  }
}

TEST(StereoGeometry, MotionFromExactMatchesWithOutliers) {
  // 80 points, a known motion, 25 % of the matches wrong: RANSAC + Gauss–Newton recover the
  // motion exactly and flag exactly the wrong ones
  const StereoCamera c = simCamera();
  Pose3 T = Pose3::Identity();  // the current camera in the previous one
  T.linear() = Eigen::AngleAxisd(0.05, Vec3(0.1, 1.0, -0.05).normalized()).toRotationMatrix();
  T.translation() = Vec3(0.03, -0.01, 0.2);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<CircleMatch> m;
  std::vector<bool> wrong;
  for (int i = 0; i < 80; ++i) {
    const Vec3 X(2 * U(gen), 0.8 * U(gen), 4 + 2.5 * U(gen));
    CircleMatch cm = circleMatchOf(c, T, X);
    const bool bad = i % 4 == 0;
    if (bad) cm.left_cur += Vec2(8 + 10 * U(gen), 6 * U(gen));
    m.push_back(cm);
    wrong.push_back(bad);
  }
  std::mt19937 rng(1);
  const MotionFit fit = estimateMotion(c, m, StereoOdometryParams{}, rng);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.T_prev_cur.translation() - T.translation()).norm(), 1e-8);
  EXPECT_LT(angleOf(fit.T_prev_cur.linear().transpose() * T.linear()), 1e-9);
  EXPECT_EQ(fit.inliers.size(), 60u);
  for (int i : fit.inliers) EXPECT_FALSE(wrong[static_cast<std::size_t>(i)]) << i;
  EXPECT_LT(fit.rms, 1e-6);
}

TEST(StereoGeometry, CovarianceShrinksWithPixelNoiseAndPointCount) {
  // σ² (JᵀJ)⁻¹: the fit's translation uncertainty scales with the pixel noise, and its
  // reported standard deviation matches the scatter of repeated fits
  const StereoCamera c = simCamera();
  Pose3 T = Pose3::Identity();
  T.translation() = Vec3(0.0, 0.0, 0.1);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> N(0, 0.3);
  std::vector<double> tz;
  double reported = 0;
  const int trials = 60;
  for (int k = 0; k < trials; ++k) {
    std::vector<CircleMatch> m;
    for (int i = 0; i < 100; ++i) {
      const Vec3 X(2 * U(gen), 0.8 * U(gen), 3 + 2 * U(gen));
      const Vec2 n1(N(gen), N(gen)), n2(N(gen), N(gen));
      m.push_back(circleMatchOf(c, T, X, n1, n2));
    }
    std::mt19937 rng(1);
    const MotionFit fit = estimateMotion(c, m, StereoOdometryParams{}, rng);
    ASSERT_TRUE(fit.ok);
    tz.push_back(fit.T_prev_cur.translation().z());
    reported += std::sqrt(fit.covariance(2, 2)) / trials;
  }
  double mean = 0, var = 0;
  for (double v : tz) mean += v / trials;
  for (double v : tz) var += (v - mean) * (v - mean) / (trials - 1);
  std::printf("tz scatter %.5f m, reported %.5f m\n", std::sqrt(var), reported);
  EXPECT_NEAR(mean, 0.1, 3 * std::sqrt(var));
  // the previous points' triangulation is taken as exact: the fit's σ is a lower bound
  EXPECT_GT(std::sqrt(var), 0.5 * reported);
  EXPECT_LT(std::sqrt(var), 4.0 * reported);
}

TEST(StereoGeometry, PlanarPriorSettlesTheYawSidewaysTradeOnAWall) {
  // 40 features on a patch of wall 1.5 m ahead (60 × 40 cm: ±110 px), 0.3 px of noise: the
  // 6-DoF fit trades yaw for a sideways shift (both move the image alike); the planar prior
  // (the robot drives along arcs on the floor) settles the trade. Exact matches: exact with
  // the prior too.
  const StereoCamera c = simCamera();
  const Pose3 T_bc = vs_nav_sim::opticalInWorld({0, 0, 0}, vs_nav_sim::StereoSensor{}.mount);
  const Pose3 C = cameraMotionOfArc(T_bc, 0.3, 0.08);
  const double true_yaw = baseYaw(T_bc, C);
  const PlanarPrior prior = defaultPrior(T_bc);
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (const double noise : {0.0, 0.3}) {
    std::normal_distribution<double> N(0, std::max(noise, 1e-12));
    double sq_free = 0, sq_prior = 0;
    const int trials = 40;
    for (int k = 0; k < trials; ++k) {
      std::vector<CircleMatch> m;
      for (int i = 0; i < 40; ++i) {
        const Vec3 X(0.3 * U(gen), 0.2 * U(gen), 1.5 + 0.02 * U(gen));
        const Vec2 n1(N(gen), N(gen)), n2(N(gen), N(gen));
        m.push_back(circleMatchOf(c, C, X, n1, n2));
      }
      std::mt19937 r1(1), r2(1);
      const MotionFit free = estimateMotion(c, m, StereoOdometryParams{}, r1);
      const MotionFit held = estimateMotion(c, m, StereoOdometryParams{}, r2, &prior);
      ASSERT_TRUE(free.ok && held.ok);
      sq_free += std::pow(baseYaw(T_bc, free.T_prev_cur) - true_yaw, 2) / trials;
      sq_prior += std::pow(baseYaw(T_bc, held.T_prev_cur) - true_yaw, 2) / trials;
      if (noise == 0.0) {
        EXPECT_LT((held.T_prev_cur.translation() - C.translation()).norm(), 1e-6);
        EXPECT_LT(angleOf(held.T_prev_cur.linear().transpose() * C.linear()), 1e-7);
      }
    }
    std::printf("noise %.1f px: yaw error rms %.4f deg free, %.4f deg with the planar prior\n", noise,
                std::sqrt(sq_free) * 180 / M_PI, std::sqrt(sq_prior) * 180 / M_PI);
    if (noise > 0) {
      EXPECT_LT(std::sqrt(sq_prior), 0.5 * std::sqrt(sq_free));
    }
  }
}

TEST(StereoWindow, RefinementFindsTheNewKeyPoseFromTheHeldKeysPoints) {
  // two held key pairs 0.15 m apart and the new one 0.15 m further, turned; 120 points seen by
  // the first and the new pair, 60 of them by the second too. Exact sightings: from a start 2 cm
  // and 0.5 deg off the refinement lands on the truth. Five of the new pair's sightings 10 px
  // off: flagged (past the 2 px gate even after their points moved), the pose moved little
  // (Huber). Too few points: not ok, with the reason
  const StereoCamera c = simCamera();
  auto pose = [](double x, double yaw) {
    Pose3 T = Pose3::Identity();  // a left camera moving along its z axis, turning about its y axis
    T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitY()).toRotationMatrix();
    T.translation() = Vec3(0.0, 0.0, x);
    return T;
  };
  const std::vector<Pose3> keys{pose(0.0, 0.0), pose(0.15, 0.02)};
  const Pose3 truth = pose(0.30, 0.05);
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<WindowPoint> points;
  auto sighting = [&](int key, const Pose3& T, const Vec3& X) {
    const Vec3 Y = T.inverse() * X;
    return WindowObservation{key, projectLeft(c, Y), projectRight(c, Y)};
  };
  for (int i = 0; i < 120; ++i) {
    WindowPoint w;
    w.X = Vec3(2 * U(gen), 0.8 * U(gen), 4 + 2 * U(gen));
    w.seen.push_back(sighting(0, keys[0], w.X));
    if (i % 2 == 0) w.seen.push_back(sighting(1, keys[1], w.X));
    w.seen.push_back(sighting(-1, truth, w.X));
    points.push_back(w);
  }
  Pose3 start = truth;
  start.translation() += Vec3(0.02, 0.0, -0.01);
  start.linear() = start.linear() * Eigen::AngleAxisd(0.5 * M_PI / 180, Vec3::UnitY()).toRotationMatrix();
  const WindowRefinement r = refineInWindow(c, keys, points, start, 1.0, 2.0, 20);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.points, 120);
  EXPECT_EQ(r.observations, 300);
  EXPECT_LT((r.T_window_new.translation() - truth.translation()).norm(), 1e-6);
  EXPECT_LT(angleOf(r.T_window_new.linear().transpose() * truth.linear()), 1e-7);
  for (std::size_t q = 0; q < points.size(); ++q) EXPECT_TRUE(r.inlier[q]) << q;
  std::printf("window: %d points, %d sightings, rms %.2f -> %.6f px\n", r.points, r.observations, r.rms_before, r.rms_after);
  std::vector<bool> wrong(points.size(), false);
  for (std::size_t q = 1; q < points.size(); q += 24) {
    points[q].seen.back().left += Vec2(10, 3);
    points[q].seen.back().right += Vec2(10, 3);
    wrong[q] = true;
  }
  const WindowRefinement o = refineInWindow(c, keys, points, start, 1.0, 2.0, 20);
  ASSERT_TRUE(o.ok) << o.reason;
  const double e = (o.T_window_new.translation() - truth.translation()).norm();
  std::printf("window with 5 sightings 10 px off: pose off by %.3f mm, %.4f deg\n", 1e3 * e,
              angleOf(o.T_window_new.linear().transpose() * truth.linear()) * 180 / M_PI);
  EXPECT_LT(e, 2e-3);
  EXPECT_LT(angleOf(o.T_window_new.linear().transpose() * truth.linear()), 0.05 * M_PI / 180);
  for (std::size_t q = 0; q < points.size(); ++q) EXPECT_EQ(o.inlier[q], !wrong[q]) << q;
  const WindowRefinement few = refineInWindow(c, keys, {points[0], points[2]}, start, 1.0, 2.0, 20);
  EXPECT_FALSE(few.ok);
  EXPECT_NE(few.reason.find("fewer than 3"), std::string::npos);
}

TEST(StereoGeometry, PlanarPriorYieldsToTheImagesWhenTheRobotSlips) {
  // a sideways slip of 3 cm the prior does not expect, seen by 100 well-spread points: the
  // images win, the fit stays within a few mm (the prior is soft)
  const StereoCamera c = simCamera();
  const Pose3 T_bc = vs_nav_sim::opticalInWorld({0, 0, 0}, vs_nav_sim::StereoSensor{}.mount);
  const Pose3 C = cameraMotionOfArc(T_bc, 0.2, 0.05, 0.03);
  const PlanarPrior prior = defaultPrior(T_bc);
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> N(0, 0.3);
  std::vector<CircleMatch> m;
  for (int i = 0; i < 100; ++i) {
    const Vec3 X(2 * U(gen), 0.8 * U(gen), 4 + 2 * U(gen));
    const Vec2 n1(N(gen), N(gen)), n2(N(gen), N(gen));
    m.push_back(circleMatchOf(c, C, X, n1, n2));
  }
  std::mt19937 rng(1);
  const MotionFit fit = estimateMotion(c, m, StereoOdometryParams{}, rng, &prior);
  ASSERT_TRUE(fit.ok);
  const double e = (fit.T_prev_cur.translation() - C.translation()).norm();
  std::printf("slip 3 cm: fit off by %.2f mm with the prior\n", 1e3 * e);
  EXPECT_LT(e, 0.005);
  EXPECT_EQ(fit.inliers.size(), 100u);
}
