// The SE(2) algebra every core uses (pose2d.h): identities, the angle kept in (-pi, pi],
// points and poses agreeing, interpolation on the short way round.
#include <cmath>

#include <gtest/gtest.h>

#include "vs_nav_common/pose2d.h"

using namespace vs_nav_common;
using Vec2 = Eigen::Vector2d;

namespace {
void expectPose(const Pose2D& a, const Pose2D& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(std::remainder(a.theta - b.theta, 2 * M_PI), 0.0, tol);
}
}  // namespace

TEST(Pose2D, ComposeInverseAndBetweenAgree) {
  const Pose2D a{1.0, -2.0, 2.9}, b{-0.5, 0.7, 1.2};
  expectPose(compose(a, inverse(a)), Pose2D{0, 0, 0});
  expectPose(compose(inverse(a), a), Pose2D{0, 0, 0});
  expectPose(compose(a, between(a, b)), b);
  expectPose(between(a, b), compose(inverse(a), b));
  // a quarter turn then a metre forward is a metre along y
  expectPose(compose(Pose2D{0, 0, M_PI / 2}, Pose2D{1, 0, 0}), Pose2D{0, 1, M_PI / 2});
  // the heading stays wrapped
  const Pose2D c = compose(Pose2D{0, 0, 3.0}, Pose2D{0, 0, 3.0});
  EXPECT_LE(std::abs(c.theta), M_PI);
  EXPECT_NEAR(c.theta, 6.0 - 2 * M_PI, 1e-12);
}

TEST(Pose2D, PointsMoveAsPosesDo) {
  const Pose2D T{2.0, 1.0, -0.7};
  const Vec2 p(0.3, -1.1);
  const Vec2 q = transformPoint(T, p);
  const Pose2D as_pose = compose(T, Pose2D{p.x(), p.y(), 0.0});
  EXPECT_NEAR(q.x(), as_pose.x, 1e-12);
  EXPECT_NEAR(q.y(), as_pose.y, 1e-12);
  const Vec2 back = transformPoint(inverse(T), q);
  EXPECT_NEAR((back - p).norm(), 0.0, 1e-12);
}

TEST(Pose2D, InterpolationTakesTheShortWayRound) {
  const Pose2D a{0, 0, 3.0}, b{2, -4, -3.0};  // 0.28 rad apart across +-pi
  expectPose(interpolate(a, b, 0.0), a);
  expectPose(interpolate(a, b, 1.0), b);
  const Pose2D m = interpolate(a, b, 0.5);
  EXPECT_NEAR(m.x, 1.0, 1e-12);
  EXPECT_NEAR(m.y, -2.0, 1e-12);
  EXPECT_NEAR(std::abs(m.theta), M_PI, 1e-9);
}
