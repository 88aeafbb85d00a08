// The stereo odometry's trajectory: bridging with the learnt wheel errors, the heading source,
// 2-D mode, and the pose history the bridges and fixes come from.
#include <gtest/gtest.h>

#include <random>

#include "vs_nav_perception/pose_history.h"

#include "stereo_fixtures.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::test;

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
