// The stamped buffer (stamped_buffer.h): the samples around a time, stamps that go back or
// are not finite refused, and the two bounds (capacity, age) keeping what brackets the
// oldest time still asked for.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "vs_nav_common/stamped_buffer.h"

using vs_nav_common::StampedBuffer;

TEST(StampedBuffer, TheSamplesAroundATime) {
  StampedBuffer<int> b;
  EXPECT_EQ(b.around(1.0).before, nullptr);
  EXPECT_EQ(b.around(1.0).after, nullptr);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(b.add(1.0 + 0.1 * i, i));
  auto a = b.around(1.25);
  ASSERT_TRUE(a.before && a.after);
  EXPECT_EQ(a.before->value, 2);
  EXPECT_EQ(a.after->value, 3);
  EXPECT_NEAR(vs_nav_common::fractionBetween(*a.before, *a.after, 1.25), 0.5, 1e-12);
  a = b.around(1.2);  // on a stamp: that sample is `before`
  EXPECT_EQ(a.before->value, 2);
  EXPECT_EQ(a.after->value, 3);
  a = b.around(0.5);
  EXPECT_EQ(a.before, nullptr);
  EXPECT_EQ(a.after->value, 0);
  a = b.around(9.0);
  EXPECT_EQ(a.before->value, 4);
  EXPECT_EQ(a.after, nullptr);
}

TEST(StampedBuffer, StampsThatGoBackOrAreNotFiniteAreRefused) {
  StampedBuffer<int> b;
  ASSERT_TRUE(b.add(2.0, 1));
  EXPECT_TRUE(b.add(2.0, 2));  // the same stamp again is kept (two sensors, one clock tick)
  EXPECT_FALSE(b.add(1.9, 3));
  EXPECT_FALSE(b.add(std::numeric_limits<double>::quiet_NaN(), 4));
  EXPECT_FALSE(b.add(std::numeric_limits<double>::infinity(), 5));
  EXPECT_EQ(b.size(), 2u);
  EXPECT_EQ(b.newest().value, 2);
  b.clear();
  EXPECT_TRUE(b.add(1.9, 3));  // a restart, the caller's decision
}

TEST(StampedBuffer, CapacityAndAgeKeepWhatBracketsTheOldestTimeAskedFor) {
  StampedBuffer<int> by_count(3);
  for (int i = 0; i < 10; ++i) by_count.add(i, i);
  EXPECT_EQ(by_count.size(), 3u);
  EXPECT_EQ(by_count.oldest().value, 7);

  StampedBuffer<int> by_age(1000, 2.0);
  for (int i = 0; i <= 100; ++i) by_age.add(0.05 * i, i);  // 0 .. 5 s
  // newest - 2 s = 3.0 s must still lie between two samples: the oldest kept is at or before it
  EXPECT_LE(by_age.oldest().stamp, 3.0 + 1e-9);
  EXPECT_GT(by_age.oldest().stamp, 3.0 - 0.05 - 1e-9);
  const auto a = by_age.around(3.01);
  EXPECT_TRUE(a.before && a.after);
}
