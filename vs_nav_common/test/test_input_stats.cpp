#include <gtest/gtest.h>

#include "vs_nav_common/input_stats.h"

using vs_nav_common::InputStats;

TEST(InputStats, RateAndAgeOfAStreamThatStops) {
  InputStats s(2.0);
  EXPECT_LT(s.age(0.0), 0.0);
  EXPECT_EQ(s.rate(0.0), 0.0);
  for (int k = 0; k <= 100; ++k) s.arrived(10.0 + k / 30.0);  // 30 Hz for 3.33 s
  const double last = 10.0 + 100 / 30.0;
  EXPECT_NEAR(s.rate(last), 30.0, 1.0);
  EXPECT_NEAR(s.age(last + 0.5), 0.5, 1e-9);
  EXPECT_NEAR(s.rate(last + 1.0), 15.0, 1.0);  // half the window empty
  EXPECT_EQ(s.rate(last + 2.5), 0.0);
  EXPECT_EQ(s.count(), 101u);
}

TEST(InputStats, AClockThatGoesBackStartsAfresh) {
  InputStats s(1.0);
  for (int k = 0; k < 10; ++k) s.arrived(100.0 + k * 0.1);
  s.arrived(1.0);
  EXPECT_NEAR(s.age(1.5), 0.5, 1e-9);
  EXPECT_NEAR(s.rate(1.5), 1.0, 1e-9);
}
