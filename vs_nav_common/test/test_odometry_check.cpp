#include <cmath>

#include <gtest/gtest.h>

#include "vs_nav_common/ros/odometry_check.h"

namespace vs_nav_common {
namespace {

nav_msgs::Odometry atRest() {
  nav_msgs::Odometry m;
  m.pose.pose.orientation.w = 1.0;
  return m;
}

TEST(OdometryCheck, AUnitQuaternionAndFiniteNumbersPass) {
  nav_msgs::Odometry m = atRest();
  m.pose.pose.orientation.z = std::sin(0.4);
  m.pose.pose.orientation.w = std::cos(0.4);
  m.pose.covariance[0] = 1e-4;
  EXPECT_EQ(odometryProblem(m), "");
  m.pose.pose.orientation.w *= 1.005;  // a driver's rounding
  EXPECT_EQ(odometryProblem(m), "");
}

TEST(OdometryCheck, ZeroAndUnnormalisedQuaternionsAreRefused) {
  for (double s : {0.0, 1e-9, 0.5, 2.0}) {
    nav_msgs::Odometry m = atRest();
    m.pose.pose.orientation.w = s;
    EXPECT_NE(odometryProblem(m).find("not a unit quaternion"), std::string::npos) << s;
  }
}

TEST(OdometryCheck, ANonFiniteCovarianceIsRefused) {
  for (int i : {0, 35}) {
    nav_msgs::Odometry m = atRest();
    m.pose.covariance[i] = NAN;
    EXPECT_EQ(odometryProblem(m), "a non-finite covariance");
    m = atRest();
    m.twist.covariance[i] = INFINITY;
    EXPECT_EQ(odometryProblem(m), "a non-finite covariance");
  }
}

TEST(OdometryCheck, EveryNonFiniteFieldOfThePoseAndTwistIsRefused) {
  for (double bad : {NAN, INFINITY, -INFINITY}) {
    for (int field = 0; field < 13; ++field) {
      nav_msgs::Odometry m = atRest();
      auto& p = m.pose.pose.position;
      auto& q = m.pose.pose.orientation;
      auto& v = m.twist.twist;
      double* fields[] = {&p.x, &p.y, &p.z, &q.x, &q.y, &q.z, &q.w, &v.linear.x, &v.linear.y, &v.linear.z,
                          &v.angular.x, &v.angular.y, &v.angular.z};
      *fields[field] = bad;
      EXPECT_NE(odometryProblem(m), "") << field << " = " << bad;
    }
  }
}

}  // namespace
}  // namespace vs_nav_common
