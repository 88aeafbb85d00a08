#include <cmath>

#include <gtest/gtest.h>

#include "vs_nav_common/clock_jump.h"

namespace vs_nav_common {
namespace {

TEST(ClockJump, ForwardAndSmallStepsBackAreNoJump) {
  ClockJump c(0.5);
  EXPECT_EQ(c.update(100.0), 0.0);
  EXPECT_EQ(c.update(100.1), 0.0);
  EXPECT_EQ(c.update(99.8), 0.0);  // within the tolerance
  EXPECT_EQ(c.update(100.2), 0.0);
  EXPECT_EQ(c.update(NAN), 0.0);
}

TEST(ClockJump, ABagLoopingIsOneJumpThenTimeGoesOnFromThere) {
  ClockJump c(0.5);
  for (int k = 0; k <= 300; ++k) EXPECT_EQ(c.update(100.0 + 0.1 * k), 0.0);  // to 130 s
  EXPECT_NEAR(c.update(100.0), 30.0, 1e-9);  // back to the bag's start
  for (int k = 1; k <= 100; ++k) EXPECT_EQ(c.update(100.0 + 0.1 * k), 0.0) << k;  // from there, no more
  EXPECT_NEAR(c.update(100.0), 10.0, 1e-9);  // and again
}

}  // namespace
}  // namespace vs_nav_common
