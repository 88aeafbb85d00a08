// The pinhole intrinsics every package uses (pinhole.h): (1.13) both ways, the half angle of
// view, and the one validation's reasons.
#include <cmath>

#include <gtest/gtest.h>

#include "vs_nav_common/pinhole.h"

using vs_nav_common::PinholeIntrinsics;

TEST(Pinhole, NormalizeAndDenormalizeAreInverse) {
  const PinholeIntrinsics K{554, 550, 319.5, 241.0, 640, 480};
  const Eigen::Vector2d m(100.25, 400.5);
  EXPECT_LT((K.denormalize(K.normalize(m)) - m).norm(), 1e-12);
  EXPECT_LT((K.K() * K.Kinv() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_TRUE(K.contains({0, 0}));
  EXPECT_FALSE(K.contains({639.5, 10}));
  const auto c = PinholeIntrinsics::centred(500, 101, 51);
  EXPECT_DOUBLE_EQ(c.cx, 50.0);
  EXPECT_DOUBLE_EQ(c.cy, 25.0);
}

TEST(Pinhole, TheHalfAngleOfViewIsTheNarrowerSides) {
  EXPECT_NEAR(PinholeIntrinsics({554, 554, 319.5, 239.5, 640, 480}).halfHorizontalFov(), std::atan(319.5 / 554), 1e-12);
  EXPECT_NEAR(PinholeIntrinsics({554, 554, 400.0, 239.5, 640, 480}).halfHorizontalFov(), std::atan(239.0 / 554), 1e-12);
  EXPECT_EQ(PinholeIntrinsics{}.halfHorizontalFov(), 0.0);  // unknown
}

TEST(Pinhole, OneValidationWithItsReasons) {
  EXPECT_EQ(validate(PinholeIntrinsics{554, 554, 319.5, 239.5, 640, 480}), "");
  EXPECT_NE(validate(PinholeIntrinsics{}).find("all zero"), std::string::npos);
  EXPECT_NE(validate(PinholeIntrinsics{-554, 554, 319.5, 239.5, 640, 480}).find("focal"), std::string::npos);
  EXPECT_NE(validate(PinholeIntrinsics{554, 554, 319.5, 239.5, 0, 480}).find("size"), std::string::npos);
  EXPECT_NE(validate(PinholeIntrinsics{554, 554, 700, 239.5, 640, 480}).find("principal point"), std::string::npos);
  EXPECT_NE(validate(PinholeIntrinsics{554, 554, NAN, 239.5, 640, 480}).find("principal point"), std::string::npos);
}
