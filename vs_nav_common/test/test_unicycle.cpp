// The base's kinematics (unicycle.h): the exact arc of (2.9) against its closed form and
// composed over many steps, stable as the turn rate vanishes; the limiter's saturation and ramp.
#include <cmath>

#include <gtest/gtest.h>

#include "vs_nav_common/unicycle.h"

using namespace vs_nav_common;

TEST(Unicycle, QuarterCircleOfUnitRadius) {
  const Pose2D p = unicycleStep({0, 0, 0}, 1.0, 1.0, M_PI / 2);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.theta, M_PI / 2, 1e-12);
}

TEST(Unicycle, StraightLine) {
  const Pose2D p = unicycleStep({1, 2, M_PI / 6}, 0.5, 0.0, 4.0);
  EXPECT_NEAR(p.x, 1 + 2 * std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(p.y, 2 + 2 * std::sin(M_PI / 6), 1e-12);
  EXPECT_NEAR(p.theta, M_PI / 6, 1e-12);
}

TEST(Unicycle, RotationInPlace) {
  const Pose2D p = unicycleStep({1, 2, 0.3}, 0.0, -0.7, 2.0);
  EXPECT_NEAR(p.x, 1, 1e-15);
  EXPECT_NEAR(p.y, 2, 1e-15);
  EXPECT_NEAR(p.theta, wrapAngle(0.3 - 1.4), 1e-12);
}

TEST(Unicycle, ArcMatchesClosedForm) {
  // (2.9) with constant v, w: a circle of radius v/w about the centre to the robot's left
  const double v = 0.4, w = 0.8, x0 = -1, y0 = 0.5, th0 = 1.1;
  const double R = v / w;
  const double cx = x0 - R * std::sin(th0), cy = y0 + R * std::cos(th0);
  for (double t : {0.01, 0.5, 1.7, 5.0, 20.0}) {
    const Pose2D p = unicycleStep({x0, y0, th0}, v, w, t);
    const double th = th0 + w * t;
    EXPECT_NEAR(p.x, cx + R * std::sin(th), 1e-12) << t;
    EXPECT_NEAR(p.y, cy - R * std::cos(th), 1e-12) << t;
    EXPECT_NEAR(p.theta, wrapAngle(th), 1e-12) << t;
  }
}

TEST(Unicycle, StepsComposeExactly) {
  Pose2D a{0.2, -0.1, -2.0};
  for (int i = 0; i < 1000; ++i) a = unicycleStep(a, 0.3, -0.45, 0.005);
  const Pose2D b = unicycleStep({0.2, -0.1, -2.0}, 0.3, -0.45, 5.0);
  EXPECT_NEAR(a.x, b.x, 1e-10);
  EXPECT_NEAR(a.y, b.y, 1e-10);
  EXPECT_NEAR(wrapAngle(a.theta - b.theta), 0.0, 1e-10);
}

TEST(Unicycle, TinyTurnRateIsStable) {
  const Pose2D a = unicycleStep({0, 0, 0}, 1.0, 1e-12, 10.0);
  EXPECT_NEAR(a.x, 10.0, 1e-9);
  EXPECT_NEAR(a.y, 0.5 * 1e-12 * 100, 1e-12);
}

TEST(Limits, SaturateAndRamp) {
  const TwistLimits l{0.5, 1.0, 1.0, 2.0};
  Twist2D t;
  t = limitTwist(t, {2.0, -5.0}, l, 0.1);
  EXPECT_NEAR(t.v, 0.1, 1e-12);
  EXPECT_NEAR(t.w, -0.2, 1e-12);
  for (int i = 0; i < 100; ++i) t = limitTwist(t, {2.0, -5.0}, l, 0.1);
  EXPECT_NEAR(t.v, 0.5, 1e-12);
  EXPECT_NEAR(t.w, -1.0, 1e-12);
  t = limitTwist(t, {0, 0}, l, 0.1);
  EXPECT_NEAR(t.v, 0.4, 1e-12);
  EXPECT_NEAR(t.w, -0.8, 1e-12);
}
