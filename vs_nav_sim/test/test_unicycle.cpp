// The simulated base's limits (its defaults and their validation); the kinematics
// themselves are vs_nav_common's (test_unicycle.cpp there).
#include <gtest/gtest.h>

#include "vs_nav_sim/unicycle.h"

using namespace vs_nav_sim;

TEST(Limits, TheBaseRampsToItsSaturatedCommand) {
  VelocityLimits l;
  l.max_v = 0.5;
  l.max_acc_v = 1.0;
  Twist2D t;
  for (int i = 0; i < 100; ++i) t = applyLimits(t, {2.0, -5.0}, l, 0.1);
  EXPECT_NEAR(t.v, 0.5, 1e-12);
  EXPECT_NEAR(t.w, -l.max_w, 1e-12);
  EXPECT_TRUE(validate(l).empty());
  l.max_acc_w = 0;
  EXPECT_NE(validate(l).find("max_acc_w"), std::string::npos);
}
