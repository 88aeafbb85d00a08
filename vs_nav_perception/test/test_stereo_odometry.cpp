// The whole stereo odometry chain on pairs the simulator's core renders (noise off) along
// known paths, and its refusal of bad input.
#include <gtest/gtest.h>

#include <vector>

#include "stereo_fixtures.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::test;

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
  EXPECT_NE(validate(StereoCamera{}).find("K is all zero"), std::string::npos) << validate(StereoCamera{});
  StereoCamera no_focal = simCamera();
  no_focal.fy = -1;
  EXPECT_NE(validate(no_focal).find("focal"), std::string::npos) << validate(no_focal);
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
