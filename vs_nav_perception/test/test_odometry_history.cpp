// The odometry at an image's stamp (odometry_history.h): between the messages around it, the
// newest moved on by its twist, and nothing where neither is believable.
#include <cmath>

#include <gtest/gtest.h>

#include "vs_nav_perception/odometry_history.h"

using namespace vs_nav_perception;

namespace {
/// base_link driving at 1 m/s while turning at 0.5 rad/s, at time t (the exact arc)
OdometrySample arcAt(double t) {
  OdometrySample s;
  const double R = 1.0 / 0.5, th = 0.5 * t;
  s.T_odom_base.translation() = Eigen::Vector3d(R * std::sin(th), R * (1 - std::cos(th)), 0.0);
  s.T_odom_base.linear() = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.v = 1.0;
  s.w = 0.5;
  s.variance = OdometryVariance{1e-4 * (1 + t), 1e-5 * (1 + t)};
  return s;
}
double yaw(const Eigen::Isometry3d& T) { return std::atan2(T(1, 0), T(0, 0)); }
}  // namespace

TEST(OdometryHistory, BetweenTheMessagesAroundTheStamp) {
  OdometryHistory h;
  for (int i = 0; i <= 5; ++i) ASSERT_TRUE(h.add(0.02 * i, arcAt(0.02 * i)));
  std::optional<OdometryVariance> var;
  const auto T = odometryAt(h, 0.05, 0.4, 0.2, &var);
  ASSERT_TRUE(T);
  // on the chord of the 2 m circle between the two: the arc's sagitta, 25 um, from it
  EXPECT_NEAR((T->translation() - arcAt(0.05).T_odom_base.translation()).norm(), 2.5e-5, 1e-6);
  EXPECT_NEAR(yaw(*T), 0.025, 1e-12);
  ASSERT_TRUE(var);
  EXPECT_DOUBLE_EQ(var->xy, arcAt(0.04).variance->xy);  // the message before the stamp's
  const auto on = odometryAt(h, 0.04, 0.4, 0.2, nullptr);  // on a message: that message
  ASSERT_TRUE(on);
  EXPECT_TRUE(on->isApprox(arcAt(0.04).T_odom_base, 1e-15));
}

TEST(OdometryHistory, TheNewestMovedOnByItsTwistAndNothingBeyond) {
  OdometryHistory h;
  for (int i = 0; i <= 5; ++i) h.add(0.02 * i, arcAt(0.02 * i));
  const auto T = odometryAt(h, 0.25, 0.4, 0.2, nullptr);  // 150 ms after the newest
  ASSERT_TRUE(T);
  EXPECT_NEAR((T->translation() - arcAt(0.25).T_odom_base.translation()).norm(), 0.0, 1e-12);  // the exact arc
  EXPECT_NEAR(yaw(*T), 0.125, 1e-12);
  EXPECT_FALSE(odometryAt(h, 0.35, 0.4, 0.2, nullptr));   // too old to move on
  EXPECT_FALSE(odometryAt(h, -0.01, 0.4, 0.2, nullptr));  // before the first
  EXPECT_FALSE(odometryAt(OdometryHistory{}, 0.0, 0.4, 0.2, nullptr));
}

TEST(OdometryHistory, AGapWiderThanAllowedIsNotBridged) {
  OdometryHistory h;
  h.add(0.0, arcAt(0.0));
  h.add(1.0, arcAt(1.0));  // a second without odometry
  std::optional<OdometryVariance> var;
  EXPECT_FALSE(odometryAt(h, 0.5, 0.4, 0.2, &var));
  EXPECT_TRUE(odometryAt(h, 0.5, 2.0, 0.2, &var));
}
