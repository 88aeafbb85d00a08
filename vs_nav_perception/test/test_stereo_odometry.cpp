// Stereo visual odometry: the geometry exactly, the stereo legs on a real pair with true
// disparity (Middlebury "aloe", Debian's opencv-doc), and the whole chain on stereo pairs
// the simulator's core renders (noise off) along known paths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vs_nav_perception/stereo_odometry.h"
#include "vs_nav_sim/camera.h"
#include "vs_nav_sim/odometry.h"
#include "vs_nav_sim/physics.h"
#include "vs_nav_sim/renderer.h"
#include "vs_nav_sim/simulation.h"
#include "vs_nav_sim/world.h"
#include "vs_nav_sim/world_geometry.h"

using namespace vs_nav_perception;

namespace {

/// The simulator's stereo pair, as its defaults make it.
StereoCamera simCamera() {
  const vs_nav_sim::StereoSensor sim;
  StereoCamera c;
  c.fx = sim.K.fx;
  c.fy = sim.K.fy;
  c.cx = sim.K.cx;
  c.cy = sim.K.cy;
  c.width = sim.K.width;
  c.height = sim.K.height;
  c.baseline = sim.baseline;
  return c;
}

/// The simulator's stereo pair (its default mounting: left camera 6 cm left of the axis,
/// 0.9 m up), rendered from a robot pose in a shipped world.
class StereoRig {
 public:
  explicit StereoRig(const std::string& world = "thesis_experiment.yaml") {
    world_ = vs_nav_sim::loadWorld(std::string(VS_NAV_SIM_WORLDS) + "/" + world);
    geometry_ = vs_nav_sim::buildGeometry(world_);
    renderer_ = std::make_unique<vs_nav_sim::SceneRenderer>(geometry_);
    physics_ = std::make_unique<vs_nav_sim::PhysicsWorld>(geometry_, world_.robot.radius, world_.robot.height);
    const vs_nav_sim::StereoSensor sim;
    K_ = sim.K;
    mount_ = sim.mount;
    baseline_ = sim.baseline;
  }
  /// The true disparity of the left pixel `m` (ray cast to the scene), or -1.
  double trueDisparity(double x, double y, double yaw, const Vec2& m) const {
    const Pose3 Tl = leftCamera(x, y, yaw);
    const Vec3 ray = Tl.linear() * Vec3((m.x() - K_.cx) / K_.fx, (m.y() - K_.cy) / K_.fy, 1.0);
    const double r = physics_->castRay(Tl.translation(), ray.normalized(), 50.0);
    if (!std::isfinite(r)) return -1;
    const double Z = r / ray.norm();
    return K_.fx * baseline_ / Z;
  }
  /// mono8 left and right views for the robot at (x, y, yaw)
  void render(double x, double y, double yaw, cv::Mat& left, cv::Mat& right) {
    const Pose3 Tl = vs_nav_sim::opticalInWorld({x, y, yaw}, mount_);
    Pose3 Tr = Tl;
    Tr.translation() += Tl.linear() * Vec3(baseline_, 0, 0);
    cv::cvtColor(renderer_->render(K_, Tl), left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(renderer_->render(K_, Tr), right, cv::COLOR_BGR2GRAY);
  }
  Pose3 leftCamera(double x, double y, double yaw) const { return vs_nav_sim::opticalInWorld({x, y, yaw}, mount_); }
  /// the left camera (optical) in base_link
  Pose3 mount() const { return vs_nav_sim::opticalInWorld({0, 0, 0}, mount_); }

 private:
  vs_nav_sim::World world_;
  vs_nav_sim::SceneGeometry geometry_;
  std::unique_ptr<vs_nav_sim::SceneRenderer> renderer_;
  std::unique_ptr<vs_nav_sim::PhysicsWorld> physics_;
  vs_nav_sim::PinholeIntrinsics K_;
  vs_nav_sim::Mount mount_;
  double baseline_ = 0.0;
};

struct Pose2 {
  double x, y, yaw;
};

double angleOf(const Mat3& R) { return Eigen::AngleAxisd(R).angle(); }
double yawOfPose(const Pose3& T) { return std::atan2(T(1, 0), T(0, 0)); }
/// A trajectory's first pair: the origin
StereoFrame firstPair() {
  StereoFrame f;
  f.first = f.trusted = f.new_key = true;
  return f;
}
/// A trusted pair, its own key pair, moved by the camera motion C from the previous one
StereoFrame trustedStep(const Pose3& C = Pose3::Identity()) {
  StereoFrame f;
  f.trusted = f.motion.ok = f.new_key = true;
  f.motion.T_prev_cur = f.T_key_cur = C;
  f.motion.covariance = Mat6::Identity() * 1e-10;
  return f;
}

struct RunStats {
  double max_fit_translation_error = 0, max_fit_rotation_error = 0;  ///< each fit (from its key pair), m, rad
  double max_path_error = 0;                                         ///< the pose against the truth along the way, m
  Pose3 final_error = Pose3::Identity();
  double distance = 0;
  int untrusted = 0, frames = 0, keys = 0, refined = 0;
  int refined_after_key = 0;  ///< refinements made at the pair right after a key pair's renewal
  double mean_ms = 0;
};

Pose3 basePose(const Pose2& p) {
  Pose3 T = Pose3::Identity();
  T.translation() = Vec3(p.x, p.y, 0);
  T.linear() = Eigen::AngleAxisd(p.yaw, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

/// VO along `path` (robot poses, 15 Hz), every pair against the truth.
RunStats runPath(StereoRig& rig, const std::vector<Pose2>& path) {
  StereoOdometry vo(simCamera(), StereoOdometryParams{}, rig.mount());
  StereoTrajectory traj(rig.mount(), StereoTrajectory::Params{});
  RunStats s;
  cv::Mat l, r;
  double ms = 0;
  std::size_t key = 0;
  bool last_new_key = false;
  for (std::size_t k = 0; k < path.size(); ++k) {
    rig.render(path[k].x, path[k].y, path[k].yaw, l, r);
    const double t = k / 15.0;
    const StereoFrame f = vo.process(l, r, t);
    const auto& st = traj.add(f, t);
    ms += f.ms;
    ++s.frames;
    if (k > 0) s.distance += std::hypot(path[k].x - path[k - 1].x, path[k].y - path[k - 1].y);
    const Pose3 truth = basePose(path.front()).inverse() * basePose(path[k]);
    const Pose3 e = truth.inverse() * st.T_odom_base;
    s.max_path_error = std::max(s.max_path_error, e.translation().norm());
    if (k > 0 && !f.trusted) {
      ++s.untrusted;
      std::printf("pair %zu untrusted: %s\n", k, f.reason.c_str());
    } else if (k > 0) {
      const Pose3 fit_truth = rig.leftCamera(path[key].x, path[key].y, path[key].yaw).inverse() *
                              rig.leftCamera(path[k].x, path[k].y, path[k].yaw);
      const Pose3 fe = fit_truth.inverse() * f.motion.T_prev_cur;
      s.max_fit_translation_error = std::max(s.max_fit_translation_error, fe.translation().norm());
      s.max_fit_rotation_error = std::max(s.max_fit_rotation_error, angleOf(fe.linear()));
      if (std::getenv("VS_NAV_VO_TRACE"))
        std::printf("pair %zu: fit error %.2f mm %.3f deg (key %zu, %d points, %d circles, %d inliers, rms %.2f px)%s\n", k,
                    1e3 * fe.translation().norm(), angleOf(fe.linear()) * 180 / M_PI, key, f.features, f.circle_matches,
                    f.inliers, f.rms, f.new_key ? " new key" : "");
    }
    s.refined_after_key += f.refined && last_new_key;
    last_new_key = f.new_key;
    if (f.new_key) key = k, ++s.keys;
    s.refined += f.refined;
    if (k + 1 == path.size()) s.final_error = e;
  }
  s.mean_ms = ms / s.frames;
  std::printf("%d pairs (%d keys), %d untrusted, %.2f m: fits within %.2f mm %.4f deg; path within %.1f mm; final %.1f mm "
              "%.3f deg; %.1f ms/pair\n",
              s.frames, s.keys, s.untrusted, s.distance, 1e3 * s.max_fit_translation_error,
              s.max_fit_rotation_error * 180 / M_PI, 1e3 * s.max_path_error, 1e3 * s.final_error.translation().norm(),
              angleOf(s.final_error.linear()) * 180 / M_PI, s.mean_ms);
  return s;
}

}  // namespace

namespace {

/// The circle match of a point X of the previous left camera after the motion T (the
/// current camera in the previous one), `n` added to the current pair's (right, left) pixels.
CircleMatch circleMatchOf(const StereoCamera& c, const Pose3& T, const Vec3& X, const Vec2& n_right = Vec2::Zero(),
                          const Vec2& n_left = Vec2::Zero()) {
  const Vec3 Y = T.inverse() * X;
  return {projectLeft(c, X), projectRight(c, X), projectRight(c, Y) + n_right, projectLeft(c, Y) + n_left};
}

}  // namespace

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

namespace {

/// base_link's motion along an arc (chord at half the heading change), as the camera's
Pose3 cameraMotionOfArc(const Pose3& T_bc, double distance, double yaw, double sideways = 0.0) {
  Pose3 M = arcMotion(distance, yaw);
  M.translation() += sideways * Vec3(-std::sin(yaw / 2), std::cos(yaw / 2), 0.0);
  return T_bc.inverse() * M * T_bc;
}

double baseYaw(const Pose3& T_bc, const Pose3& C) {
  const Pose3 M = T_bc * C * T_bc.inverse();
  return std::atan2(M(1, 0), M(0, 0));
}

PlanarPrior defaultPrior(const Pose3& T_bc) { return planarPriorOf(StereoOdometryParams{}, T_bc); }

}  // namespace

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

TEST(StereoTrajectory, BridgesAreCorrectedByTheWheelOdometrysLearntErrors) {
  // trusted VO (exact here) over 6 m and 270 deg of turns teaches the wheel odometry's
  // systematic errors (the simulator's model: 1 % distance, 2 % turn scale, 0.005 rad/m
  // drift; its noise off); then a 90 deg turn and 1 m the VO cannot see, bridged by the wheel
  // odometry: corrected, the heading is off by a fraction of the raw bridge's error
  const Pose3 T_bc = vs_nav_sim::opticalInWorld({0, 0, 0}, vs_nav_sim::StereoSensor{}.mount);
  vs_nav_sim::OdometryModel model;
  model.linear_noise = model.angular_noise = 0.0;
  struct Leg {
    double v, w, t;
    bool seen;
  };
  std::vector<Leg> legs;
  for (int k = 0; k < 3; ++k) {
    legs.push_back({0.3, 0.0, 2.0 / 0.3, true});
    legs.push_back({0.0, k == 1 ? -0.6 : 0.6, (M_PI / 2) / 0.6, true});
  }
  legs.push_back({0.0, 0.6, (M_PI / 2) / 0.6, false});
  legs.push_back({0.3, 0.05, 1.0 / 0.3, false});
  double final_error[2] = {0, 0};
  for (const bool calibrate : {false, true}) {
    StereoTrajectory::Params tp;
    tp.calibrate_wheel = calibrate;
    StereoTrajectory traj(T_bc, tp);
    vs_nav_sim::WheelOdometry wheel(model, 1);
    vs_nav_sim::Pose2D truth{0, 0, 0};
    const double dt = 1.0 / 15;
    double t = 0;
    auto wheelPose = [&]() { return basePose({wheel.pose().x, wheel.pose().y, wheel.pose().theta}); };
    const StereoFrame first = firstPair();
    traj.add(first, t, wheelPose());
    for (const Leg& leg : legs) {
      for (int k = 0; k < static_cast<int>(std::round(leg.t / dt)); ++k) {
        const double ds = leg.v * dt, dth = leg.w * dt;
        // the true step along the arc, as the camera's motion
        const Pose3 M = arcMotion(ds, dth);
        truth = {truth.x + ds * std::cos(truth.theta + dth / 2), truth.y + ds * std::sin(truth.theta + dth / 2),
                 truth.theta + dth};
        wheel.update(ds, dth);
        t += dt;
        StereoFrame f;
        f.trusted = leg.seen;
        f.new_key = true;  // every pair a key pair: the fit is the step
        f.reason = leg.seen ? "" : "textureless";
        f.motion.ok = leg.seen;
        f.motion.T_prev_cur = f.T_key_cur = T_bc.inverse() * M * T_bc;
        f.motion.covariance = Mat6::Identity() * 1e-10;
        traj.add(f, t, wheelPose());
      }
    }
    const Pose3 e = basePose({truth.x, truth.y, truth.theta}).inverse() * traj.state().T_odom_base;
    final_error[calibrate] = angleOf(e.linear());
    std::printf("calibrate %d: heading off by %.3f deg, position by %.1f mm (%s)\n", calibrate,
                angleOf(e.linear()) * 180 / M_PI, 1e3 * e.translation().norm(), traj.calibration().describe().c_str());
    if (calibrate) {
      EXPECT_NEAR(traj.calibration().distanceScale(), 1 / model.linear_scale, 0.002);
      EXPECT_NEAR(traj.calibration().turnScale(), 1 / model.angular_scale, 0.002);
      EXPECT_NEAR(traj.calibration().headingDrift(), -model.heading_drift / model.angular_scale, 0.001);
    }
  }
  EXPECT_GT(final_error[0], 1.5 * M_PI / 180);  // 2 % of 90 deg and the drift
  EXPECT_LT(final_error[1], 0.1 * final_error[0]);
}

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

TEST(StereoOdometryRendered, ForwardMotionFrameByFrame) {
  // straight ahead at 0.3 m/s (2 cm per pair), 2 m
  StereoRig rig;
  std::vector<Pose2> path;
  for (int k = 0; k <= 100; ++k) path.push_back({-0.5 + 0.02 * k, -1.0, 0.0});
  const RunStats s = runPath(rig, path);
  EXPECT_EQ(s.untrusted, 0);
  EXPECT_LT(s.max_fit_translation_error, 0.01);  // each fit, noise-free images, up to 0.4 m from its key pair
  EXPECT_LT(s.max_fit_rotation_error, 0.1 * M_PI / 180);
  EXPECT_LT(s.max_path_error, 0.01 * s.distance);  // under 1 % of the distance, all the way
  EXPECT_EQ(s.refined, s.keys - 1);  // every key pair after the first refined against the window
  EXPECT_EQ(s.refined_after_key, s.refined);  // ... at the pair after its renewal (the renewal's pair stays cheap)
  EXPECT_LT(angleOf(s.final_error.linear()), 0.2 * M_PI / 180);
}

TEST(StereoOdometryRendered, RotationInPlace) {
  // 0.6 rad/s (0.04 rad per pair), 120°
  StereoRig rig;
  std::vector<Pose2> path;
  for (int k = 0; k <= 52; ++k) path.push_back({1.0, 0.0, 0.04 * k});
  const RunStats s = runPath(rig, path);
  EXPECT_EQ(s.untrusted, 0);
  EXPECT_LT(s.max_fit_rotation_error, 0.1 * M_PI / 180);
  EXPECT_LT(angleOf(s.final_error.linear()), 0.2 * M_PI / 180);  // of 120°
  EXPECT_LT(s.max_path_error, 0.01);  // the robot turned on the spot
}

TEST(StereoOdometryRendered, Arc) {
  // v = 0.3 m/s, w = 0.3 rad/s: a quarter circle of radius 1 m
  StereoRig rig;
  std::vector<Pose2> path;
  for (int k = 0; k <= 79; ++k) {
    const double th = 0.02 * k;
    path.push_back({0.5 + std::sin(th), 0.5 - std::cos(th), th});
  }
  const RunStats s = runPath(rig, path);
  EXPECT_EQ(s.untrusted, 0);
  EXPECT_LT(s.max_fit_translation_error, 0.005);
  EXPECT_LT(s.max_path_error, 0.01 * s.distance);
  EXPECT_LT(angleOf(s.final_error.linear()), 0.3 * M_PI / 180);  // of 90°
}

TEST(StereoOdometryRendered, TexturelessAndFrozenFramesAreNotTrustedAndNeverJump) {
  StereoRig rig;
  StereoOdometry vo(simCamera(), StereoOdometryParams{}, rig.mount());
  StereoTrajectory::Params tp;
  tp.hold_time = 0.5;
  StereoTrajectory traj(rig.mount(), tp);
  StereoTrajectory bridged(rig.mount(), tp);  // the wheel odometry (exact here) over untrusted pairs
  cv::Mat l, r;
  double t = 0;
  int shade = 0;  // blank walls, but not the same image twice (that is a frozen camera)
  auto step = [&](double x, bool blank, bool frozen) {
    if (!frozen) {
      rig.render(x, 0.0, 0.0, l, r);
      if (blank) l.setTo(100 + (++shade % 50)), r.setTo(100 + shade % 50);
    }
    const StereoFrame f = vo.process(l, r, t);
    const auto st = traj.add(f, t);
    Pose3 wheel = Pose3::Identity();  // the wheel odometry's pose, offset from the VO's origin
    wheel.translation() = Vec3(x + 5.0, -2.0, 0.0);
    const auto& b = bridged.add(f, t, wheel);
    EXPECT_EQ(b.bridged, !f.trusted && !f.first);
    if (b.bridged) {
      EXPECT_NEAR(b.T_odom_base.translation().x(), x, 0.01);
    }
    t += 1.0 / 15;
    return std::make_pair(f, st);
  };
  double x = 0;
  for (int k = 0; k < 10; ++k, x += 0.02) step(x, false, false);
  const double v = traj.state().twist.x();
  EXPECT_NEAR(v, 0.3, 0.01);
  // a blank wall: not trusted, the last velocity carries the pose on smoothly for hold_time
  double px_last = traj.state().T_odom_base.translation().x();
  for (int k = 0; k < 5; ++k, x += 0.02) {
    const auto [f, st] = step(x, true, false);
    EXPECT_FALSE(f.trusted);
    EXPECT_FALSE(st.trusted);
    // the first blank pair breaks the circle; from the second on there is nothing to detect
    if (k > 0) {
      EXPECT_NE(f.reason.find("textureless"), std::string::npos) << f.reason;
    }
    const double px = st.T_odom_base.translation().x();
    EXPECT_NEAR(px - px_last, st.holding ? v / 15 : 0.0, 1e-4);
    px_last = px;
  }
  // held for 5 pairs (0.33 s < 0.5 s); 5 more: standstill, no jump, covariance growing
  double cov = traj.state().pose_covariance(0, 0);
  for (int k = 0; k < 5; ++k, x += 0.02) {
    const auto [f, st] = step(x, true, false);
    EXPECT_LE(std::abs(st.T_odom_base.translation().x() - px_last), v / 15 + 1e-4);
    px_last = st.T_odom_base.translation().x();
    EXPECT_GT(st.pose_covariance(0, 0), cov);
    cov = st.pose_covariance(0, 0);
  }
  EXPECT_FALSE(traj.state().holding);
  EXPECT_EQ(traj.state().twist.norm(), 0.0);
  // a frozen camera: the same pair again
  x -= 0.02;
  step(x, false, false);
  const auto [f, st] = step(x, false, true);
  EXPECT_FALSE(f.trusted);
  EXPECT_NE(f.reason.find("frozen"), std::string::npos) << f.reason;
  // texture again: trusted at once
  x += 0.02;
  EXPECT_TRUE(step(x, false, false).first.trusted);
}

TEST(StereoTrajectory, HeadingSourceHoldsTheHeadingTheVoDrifts) {
  // the VO's steps exact but for a yaw error of 0.5 mrad per pair (plus noise); the heading
  // source (the laser odometry's role) the true heading in its own frame with 0.3 mrad of
  // noise that does not accumulate, 20 ms behind each pair. Then the source is gone for
  // 2 s, comes back in a new frame (a restart), and jumps once: the pose never jumps, the
  // source is anchored again, and the heading holds where the VO alone drifts. With the
  // source's heading as it is (heading_gain 1) and filtered (the default gain k: a steady lag
  // of b (1 - k) / k behind a VO drifting b per pair)
  const Pose3 T_bc = vs_nav_sim::opticalInWorld({0, 0, 0}, vs_nav_sim::StereoSensor{}.mount);
  const double bias = 5e-4;  // rad per pair
  for (const double gain : {1.0, StereoTrajectory::Params{}.heading_gain}) {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    StereoTrajectory::Params tp;
    tp.heading_gain = gain;
    StereoTrajectory aided(T_bc, tp), alone(T_bc, tp);
    const double lag_error = bias * (1 - gain) / gain;
    const double dt = 1.0 / 15, lag = 0.02;
    double t = 0;
    Pose2 truth{0, 0, 0};
    Pose3 source_frame = basePose({3.0, -1.0, 1.0});  // the source's odom frame, in the VO's
    auto along = [](const Pose2& p, double v, double w, double s) {
      return Pose2{p.x + v * s * std::cos(p.yaw + w * s / 2), p.y + v * s * std::sin(p.yaw + w * s / 2), p.yaw + w * s};
    };
    const StereoFrame first = firstPair();
    aided.add(first, t, std::nullopt, StampedPose3{t, source_frame * basePose(truth)});
    alone.add(first, t);
    EXPECT_TRUE(aided.state().heading_aided);
    int pairs = 0, aided_pairs = 0;
    double max_jump = 0;  // rad: the pose's turn at a pair against the true one
    // legs: v m/s, w rad/s, pairs, the source there
    enum Source { kOn, kOff, kRestart, kJump };
    struct Leg {
      double v, w;
      int pairs;
      Source source;
    };
    const std::vector<Leg> legs = {{0.3, 0.0, 100, kOn},   {0.0, 0.6, 39, kOn},  {0.3, 0.05, 100, kOn},
                                   {0.0, -0.6, 39, kOn},  {0.3, 0.0, 100, kOn}, {0.0, 0.6, 30, kOff},
                                   {0.3, 0.0, 1, kRestart}, {0.3, 0.0, 60, kOn},  {0.0, 0.6, 1, kJump},
                                   {0.0, 0.6, 40, kOn},   {0.3, 0.0, 60, kOn}};
    double error_before_gap = 0, error_after_gap = 0;
    for (const Leg& leg : legs) {
      if (leg.source == kOff) error_before_gap = std::remainder(yawOfPose(aided.state().T_odom_base) - truth.yaw, 2 * M_PI);
      if (leg.source == kRestart) source_frame = basePose({-2.0, 4.0, -2.0});
      if (leg.source == kJump) source_frame = basePose({0, 0, 0.3}) * source_frame;
      for (int k = 0; k < leg.pairs; ++k) {
        const Pose2 next = along(truth, leg.v, leg.w, dt);
        const Pose3 M = arcMotion(leg.v * dt, leg.w * dt);
        Pose3 M_vo = M;  // the VO's error: a yaw bias and noise per pair
        M_vo.linear() = Eigen::AngleAxisd(bias + 2e-4 * n(rng), Vec3::UnitZ()).toRotationMatrix() * M.linear();
        const Pose2 at_fix = along(truth, leg.v, leg.w, dt - lag);
        truth = next;
        t += dt;
        const StereoFrame f = trustedStep(T_bc.inverse() * M_vo * T_bc);
        std::optional<StampedPose3> fix;
        if (leg.source != kOff)
          fix = StampedPose3{t - lag, source_frame * basePose({at_fix.x, at_fix.y, at_fix.yaw + 3e-4 * n(rng)})};
        const double yaw_before = yawOfPose(aided.state().T_odom_base);
        const auto& s = aided.add(f, t, std::nullopt, fix);
        alone.add(f, t);
        ++pairs;
        aided_pairs += s.heading_aided;
        max_jump = std::max(max_jump, std::abs(std::remainder(yawOfPose(s.T_odom_base) - yaw_before - leg.w * dt, 2 * M_PI)));
        if (leg.source == kOff || leg.source == kRestart || leg.source == kJump) {
          EXPECT_FALSE(s.heading_aided) << "pair " << pairs;
        }
        if (leg.source == kJump) {
          EXPECT_NE(s.reason.find("heading_max_gap"), std::string::npos) << s.reason;
        }
      }
      if (leg.source == kRestart) error_after_gap = std::remainder(yawOfPose(aided.state().T_odom_base) - truth.yaw, 2 * M_PI);
    }
    const double error_aided = std::remainder(yawOfPose(aided.state().T_odom_base) - truth.yaw, 2 * M_PI);
    const double error_alone = std::remainder(yawOfPose(alone.state().T_odom_base) - truth.yaw, 2 * M_PI);
    const Vec3 p_truth(truth.x, truth.y, 0);
    const double pos_aided = (aided.state().T_odom_base.translation() - p_truth).norm();
    const double pos_alone = (alone.state().T_odom_base.translation() - p_truth).norm();
    std::printf("gain %.2f: heading off by %.3f deg aided (%.3f before the gap, %.3f after), %.3f deg alone; position %.1f / %.1f mm; "
                "%d of %d pairs aided; largest turn error at a pair %.4f rad\n",
                gain, error_aided * 180 / M_PI, error_before_gap * 180 / M_PI, error_after_gap * 180 / M_PI,
                error_alone * 180 / M_PI, 1e3 * pos_aided, 1e3 * pos_alone, aided_pairs, pairs, max_jump);
    EXPECT_GT(std::abs(error_alone), 12 * M_PI / 180);             // 570 pairs of 0.5 mrad
    EXPECT_NEAR(error_before_gap, lag_error, 0.003);               // the source's noise and lag, not the VO's drift
    EXPECT_NEAR(error_after_gap, error_before_gap + 31 * bias, 0.006);  // the VO's drift over the gap, kept
    EXPECT_NEAR(error_aided, error_after_gap + lag_error, 0.004);  // held from there on, through the jump
    EXPECT_LT(pos_aided, 0.2 * pos_alone);
    EXPECT_LT(max_jump, 0.003);                                    // never a jump
    EXPECT_EQ(aided_pairs, pairs - 32);                            // the gap, the restart and the jump
  }
}

TEST(StereoTrajectory, HeadingSourceWhileTheVoHoldsIsCheckedForJumpsOnly) {
  // the VO untrusted without a bridge (holding, then standstill: its turn a guess of 0) while
  // the robot turns 0.04 rad per pair (more than heading_max_gap): the source's turns are
  // taken as they are (no filtering against a guess); a jump of 0.3 rad is not
  StereoTrajectory traj(Pose3::Identity(), StereoTrajectory::Params{});
  const StereoFrame first = firstPair();
  traj.add(first, 0.0, std::nullopt, StampedPose3{0.0, Pose3::Identity()});
  StereoFrame blank;
  blank.reason = "textureless";
  double yaw = 0.0;
  for (int k = 1; k <= 20; ++k) {
    yaw += 0.04;
    const auto& s = traj.add(blank, k / 15.0, std::nullopt, StampedPose3{k / 15.0, basePose({0, 0, yaw})});
    EXPECT_TRUE(s.heading_aided) << k;
    EXPECT_FALSE(s.trusted);
  }
  EXPECT_NEAR(yawOfPose(traj.state().T_odom_base), yaw, 1e-9);
  const auto& s = traj.add(blank, 21 / 15.0, std::nullopt, StampedPose3{21 / 15.0, basePose({0, 0, yaw + 0.04 + 0.3})});
  EXPECT_FALSE(s.heading_aided);
}

TEST(StereoTrajectory, TwoDModeKeepsThePoseOnTheFloor) {
  // the VO's steps with errors off the floor (1 mm of height, 1 mrad of roll and pitch per
  // pair): in 2-D mode the pose stays on the floor and its heading and path are the steps'
  // floor motions; without it the pose is the VO's chain as it is
  const Pose3 T_bc = vs_nav_sim::opticalInWorld({0, 0, 0}, vs_nav_sim::StereoSensor{}.mount);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  StereoTrajectory::Params three_d;
  three_d.two_d_mode = false;
  StereoTrajectory flat(T_bc, StereoTrajectory::Params{}), chain(T_bc, three_d);
  const StereoFrame first = firstPair();
  flat.add(first, 0.0);
  chain.add(first, 0.0);
  Pose3 vo = Pose3::Identity(), floor = Pose3::Identity();
  for (int k = 1; k <= 300; ++k) {
    Pose3 M = arcMotion(0.02, k % 100 < 50 ? 0.0 : 0.04);
    Pose3 off = Pose3::Identity();
    off.translation() = Vec3(0, 0, 1e-3 * n(rng));
    off.linear() = (Eigen::AngleAxisd(1e-3 * n(rng), Vec3::UnitX()) * Eigen::AngleAxisd(1e-3 * n(rng), Vec3::UnitY()))
                       .toRotationMatrix();
    M = M * off;
    const StereoFrame f = trustedStep(T_bc.inverse() * M * T_bc);
    const auto& s = flat.add(f, k / 15.0);
    chain.add(f, k / 15.0);
    vo = vo * M;
    Pose3 F = Pose3::Identity();
    F.translation() = Vec3(M.translation().x(), M.translation().y(), 0);
    F.linear() = Eigen::AngleAxisd(yawOfPose(M), Vec3::UnitZ()).toRotationMatrix();
    floor = floor * F;
    ASSERT_NEAR(s.T_odom_base.translation().z(), 0.0, 1e-12);
    ASSERT_NEAR(s.T_odom_base(2, 2), 1.0, 1e-12);  // no roll, no pitch
    ASSERT_LT((s.T_odom_base.matrix() - floor.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_DOUBLE_EQ(s.twist(2), 0.0);
    EXPECT_DOUBLE_EQ(s.twist(3), 0.0);
    EXPECT_DOUBLE_EQ(s.twist(4), 0.0);
    EXPECT_LE(s.pose_covariance(2, 2), 1e-8);
  }
  EXPECT_LT((chain.state().T_odom_base.matrix() - vo.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(std::abs(chain.state().T_odom_base.translation().z()), 1e-3);  // the VO's chain rose or sank
}

TEST(StereoTrajectory, HeadingFixesOutsideTheVosRecentPairsAreNotUsed) {
  StereoTrajectory traj(Pose3::Identity(), StereoTrajectory::Params{});
  const StereoFrame first = firstPair();
  traj.add(first, 10.0, std::nullopt, StampedPose3{10.0, Pose3::Identity()});
  const StereoFrame f = trustedStep();
  EXPECT_TRUE(traj.add(f, 10.1, std::nullopt, StampedPose3{10.05, Pose3::Identity()}).heading_aided);
  EXPECT_FALSE(traj.add(f, 10.2, std::nullopt, StampedPose3{5.0, Pose3::Identity()}).heading_aided);   // older than the pairs kept
  EXPECT_FALSE(traj.add(f, 10.3, std::nullopt, StampedPose3{10.5, Pose3::Identity()}).heading_aided);  // after the pair
  Pose3 bad = Pose3::Identity();
  bad(0, 0) = std::nan("");
  EXPECT_FALSE(traj.add(f, 10.4, std::nullopt, StampedPose3{10.4, bad}).heading_aided);
  EXPECT_TRUE(traj.state().T_odom_base.matrix().allFinite());
  EXPECT_FALSE(traj.add(f, 10.5, std::nullopt, StampedPose3{10.5, Pose3::Identity()}).heading_aided);  // anchored again
  EXPECT_TRUE(traj.add(f, 10.6, std::nullopt, StampedPose3{10.6, Pose3::Identity()}).heading_aided);
  // the VO's turns are kept for 30 pairs: a fix from before them is not placed
  for (int k = 1; k <= 30; ++k) traj.add(f, 10.6 + 0.1 * k, std::nullopt, StampedPose3{10.6 + 0.1 * k, Pose3::Identity()});
  EXPECT_TRUE(traj.add(f, 13.7, std::nullopt, StampedPose3{10.9, Pose3::Identity()}).heading_aided);   // 28 pairs back
  EXPECT_FALSE(traj.add(f, 13.8, std::nullopt, StampedPose3{10.7, Pose3::Identity()}).heading_aided);  // 31 back
  StereoTrajectory::Params p;
  p.heading_max_gap = 0.0;
  EXPECT_THROW(StereoTrajectory(Pose3::Identity(), p), std::invalid_argument);
}

TEST(StereoOdometryInput, PoseHistoryInterpolatesAndRefusesGaps) {
  PoseHistory h(0.2, 0.1);
  Pose3 a = Pose3::Identity(), b = Pose3::Identity();
  b.translation() = Vec3(1, 0, 0);
  b.linear() = Eigen::AngleAxisd(0.2, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_FALSE(h.at(0.0));
  h.add(0.0, a);
  h.add(0.1, b);
  const auto m = h.at(0.05);
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(m->linear()).angle(), 0.1, 1e-12);
  EXPECT_NEAR(h.stampedAt(0.05)->stamp, 0.05, 1e-12);
  EXPECT_TRUE(h.at(0.15));   // just after the newest
  EXPECT_NEAR(h.stampedAt(0.15)->stamp, 0.1, 1e-12);  // the newest, held: its own stamp
  EXPECT_FALSE(h.at(0.3));   // too long after it
  EXPECT_FALSE(h.at(-0.1));  // before the oldest
  h.add(0.5, a);             // a gap of 0.4 s: not interpolated across
  EXPECT_FALSE(h.at(0.35));
  h.add(0.4, b);             // backwards: dropped
  EXPECT_TRUE(h.at(0.55)->isApprox(a));
}

TEST(StereoOdometryInput, BadInputIsRefusedAndChangesNothing) {
  StereoCamera c = simCamera();
  StereoOdometry vo(c, StereoOdometryParams{});
  const cv::Mat l(480, 640, CV_8UC1, cv::Scalar(0)), small(240, 320, CV_8UC1, cv::Scalar(0)),
      colour(480, 640, CV_8UC3, cv::Scalar(0));
  auto f = vo.process(l, small, 0.0);
  EXPECT_TRUE(f.refused);
  EXPECT_NE(f.reason.find("differ in size"), std::string::npos) << f.reason;
  f = vo.process(small, small, 0.0);
  EXPECT_TRUE(f.refused);
  EXPECT_NE(f.reason.find("calibration"), std::string::npos) << f.reason;
  f = vo.process(colour, colour, 0.0);
  EXPECT_TRUE(f.refused);
  EXPECT_NE(f.reason.find("mono8"), std::string::npos) << f.reason;
  f = vo.process(l, l, 1.0);
  EXPECT_TRUE(f.first);
  f = vo.process(l, l, 1.0);
  EXPECT_TRUE(f.refused);
  EXPECT_NE(f.reason.find("stamp"), std::string::npos) << f.reason;
  f = vo.process(l, l, std::nan(""));
  EXPECT_TRUE(f.refused);
  // refused pairs leave the trajectory alone
  StereoTrajectory traj(Pose3::Identity(), StereoTrajectory::Params{});
  traj.add(vo.process(l, l, 2.0), 2.0);
  const auto before = traj.state().T_odom_base;
  traj.add(vo.process(l, small, 3.0), 3.0);
  EXPECT_TRUE(traj.state().T_odom_base.isApprox(before));
  // a zero baseline, no calibration: a clear error naming it
  c.baseline = 0;
  try {
    StereoOdometry bad(c, StereoOdometryParams{});
    ADD_FAILURE() << "zero baseline accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("baseline"), std::string::npos) << e.what();
  }
  EXPECT_NE(validate(StereoCamera{}).find("focal"), std::string::npos);
  // from camera_info's P: the simulator's pair, then a right view with another focal length
  const double Pl[12] = {554, 0, 319.5, 0, 0, 554, 239.5, 0, 0, 0, 1, 0};
  double Pr[12] = {554, 0, 319.5, -554 * 0.12, 0, 554, 239.5, 0, 0, 0, 1, 0};
  StereoCamera from;
  EXPECT_EQ(stereoCameraFromProjections(Pl, Pr, 640, 480, from), "");
  EXPECT_NEAR(from.baseline, 0.12, 1e-12);
  Pr[0] = 500;
  EXPECT_NE(stereoCameraFromProjections(Pl, Pr, 640, 480, from).find("rectified"), std::string::npos);
  Pr[0] = 554;
  Pr[3] = 0;
  EXPECT_NE(stereoCameraFromProjections(Pl, Pr, 640, 480, from).find("baseline"), std::string::npos);
  StereoOdometryParams p;
  p.min_inliers = 1;
  p.klt_window = 4;
  const std::string why = validate(p);
  EXPECT_NE(why.find("min_inliers"), std::string::npos) << why;
  EXPECT_NE(why.find("klt_window"), std::string::npos) << why;
}
