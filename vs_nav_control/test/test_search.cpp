// SEARCH on its own: a pause, then turns of one step each followed by a pause that ends when
// a detection has looked at a frame taken still (or after the pause's bound); bounded.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "vs_nav_control/search.h"

using namespace vs_nav_control;

namespace {

constexpr double kNone = -std::numeric_limits<double>::infinity();

SearchParams params() {
  SearchParams p;
  p.speed = 0.5;
  p.step = 0.6;
  p.settle = 0.25;
  p.pause = 1.5;
  p.max_angle = 2 * M_PI;
  return p;
}

}  // namespace

TEST(SearchSteps, APauseUntilAStillFrameIsLookedAtThenAStep) {
  Search s(params());
  s.start(10.0, 0.3, -1.0);
  s.turnedTo(0.3);
  // still: no detection yet, then one on a frame taken before the robot settled
  EXPECT_EQ(s.command(10.1, kNone).w, 0.0);
  EXPECT_EQ(s.command(10.2, 10.2).w, 0.0);
  EXPECT_EQ(s.command(10.3, 10.2).w, 0.0);
  // a detection on a frame settle s after the pause began ends it; the turn goes right
  EXPECT_EQ(s.command(10.4, 10.25).w, 0.0);
  double theta = 0.3, t = 10.4;
  int turning = 0;
  for (; turning < 100; ++turning) {
    t += 0.1;
    const Command c = s.command(t, 10.25);
    if (c.w == 0.0) break;
    EXPECT_EQ(c.v, 0.0);
    EXPECT_EQ(c.w, -0.5);
    theta += c.w * 0.1;
    s.turnedTo(theta);
  }
  // a step is 0.6 rad at 0.05 rad a cycle: 12 cycles (13 by rounding), then a pause again
  EXPECT_GE(turning, 12);
  EXPECT_LE(turning, 13);
  EXPECT_GE(s.turned(), 0.6 - 1e-9);
  EXPECT_FALSE(s.exhausted());
  EXPECT_EQ(s.command(t + 0.1, 10.25).w, 0.0);  // the old detection does not end the new pause
}

TEST(SearchSteps, APauseEndsAfterItsBoundWithoutADetection) {
  Search s(params());
  s.start(0.0, 0.0, 1.0);
  EXPECT_EQ(s.command(1.5, kNone).w, 0.0);  // not beyond the bound yet
  EXPECT_EQ(s.command(1.6, kNone).w, 0.0);  // beyond: the pause ends this cycle
  EXPECT_EQ(s.command(1.7, kNone).w, 0.5);  // and the turn (left) begins
}

TEST(SearchSteps, BoundedByItsMaximumTurnEitherWay) {
  Search s(params());
  s.start(0.0, 3.0, 1.0);
  double theta = 3.0;
  for (int k = 0; k < 70; ++k) {
    theta = wrapAngle(theta + 0.1);  // across ±π: what counts is the turn
    s.turnedTo(theta);
  }
  EXPECT_NEAR(s.turned(), 7.0, 1e-9);
  EXPECT_TRUE(s.exhausted());
  // a new search starts from nothing
  s.start(10.0, theta, -1.0);
  EXPECT_EQ(s.turned(), 0.0);
  EXPECT_FALSE(s.exhausted());
}

TEST(SearchSteps, ParametersAreChecked) {
  EXPECT_EQ(validate(params()), "");
  SearchParams p = params();
  p.speed = 0.0;
  EXPECT_NE(validate(p), "");
  p = params();
  p.settle = -0.1;
  EXPECT_NE(validate(p), "");
}
