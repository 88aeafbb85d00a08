// The laser-point memory: points kept in odom while the robot moves and the laser no longer
// sees them, thinned to one per cell, forgotten once older than the memory's duration.
#include <gtest/gtest.h>

#include <cmath>

#include "vs_nav_control/laser_memory.h"

using namespace vs_nav_control;
using vs_nav_obstacles::Points;

TEST(LaserMemory, PointsStayWhereTheyWereSeenAsTheRobotMoves) {
  LaserMemory m(60.0, 0.05);
  m.add(Points{Vec2(1.0, 0.0)}, 0.0);  // 1 m ahead of the robot at the origin
  m.add(Points{}, 1.0);                // the laser no longer sees it
  // the robot drove 0.6 m and turned left a quarter turn: the point is 0.4 m to its right
  const auto near = m.aroundRobot(Pose2D{0.6, 0.0, M_PI / 2}, 1.0);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_NEAR(near[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(near[0].y(), -0.4, 1e-12);
  // driven on past it: behind, then out of reach
  const auto behind = m.aroundRobot(Pose2D{1.5, 0.0, 0.0}, 1.0);
  ASSERT_EQ(behind.size(), 1u);
  EXPECT_NEAR(behind[0].x(), -0.5, 1e-12);
  EXPECT_NEAR(behind[0].y(), 0.0, 1e-12);
  EXPECT_TRUE(m.aroundRobot(Pose2D{2.5, 0.0, 0.0}, 1.0).empty());
  // in odom it has not moved
  const auto w = m.within(Vec2(0.5, 0.5), 1.0);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], Vec2(1.0, 0.0));
  EXPECT_TRUE(m.within(Vec2(0.5, 0.5), 0.7).empty());
}

TEST(LaserMemory, AScanForgetsWhatIsOlderThanTheDuration) {
  LaserMemory m(2.0, 0.05);
  m.add(Points{Vec2(1.0, 0.0)}, 0.0);
  m.add(Points{Vec2(0.0, 1.0)}, 1.5);
  EXPECT_EQ(m.size(), 2u);
  m.add(Points{}, 2.0);  // exactly the duration: kept
  EXPECT_EQ(m.size(), 2u);
  m.add(Points{}, 2.1);  // the first is older
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m.within(Vec2(0.0, 0.0), 2.0).front(), Vec2(0.0, 1.0));
  // seen again: remembered anew
  m.add(Points{Vec2(1.0, 0.0)}, 3.0);
  EXPECT_EQ(m.size(), 2u);
  m.add(Points{}, 4.0);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m.within(Vec2(0.0, 0.0), 2.0).front(), Vec2(1.0, 0.0));
}

TEST(LaserMemory, OnePointPerCellTheNewest) {
  LaserMemory m(60.0, 0.05);
  // the first two share the cell [1.00, 1.05) x [0, 0.05)
  m.add(Points{Vec2(1.01, 0.01), Vec2(1.04, 0.04), Vec2(1.06, 0.01)}, 0.0);
  EXPECT_EQ(m.size(), 2u);
  m.add(Points{Vec2(1.02, 0.03)}, 1.0);  // that cell again
  EXPECT_EQ(m.size(), 2u);
  // the latest scan's points left out (what the scan itself holds): the other cell's only
  const auto older = m.within(Vec2(1.0, 0.0), 0.5, 1.0);
  ASSERT_EQ(older.size(), 1u);
  EXPECT_EQ(older[0], Vec2(1.06, 0.01));
  const auto all = m.within(Vec2(1.0, 0.0), 0.5);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_TRUE(all[0] == Vec2(1.02, 0.03) || all[1] == Vec2(1.02, 0.03));
  // the cells either side of the axes are distinct
  m.add(Points{Vec2(-0.01, -0.01), Vec2(0.01, 0.01), Vec2(-0.01, 0.01), Vec2(0.01, -0.01)}, 2.0);
  EXPECT_EQ(m.size(), 6u);
}

TEST(LaserMemory, WhatTheLaserNowSeesThroughIsForgottenTheRestKept) {
  LaserMemory m(60.0, 0.05);
  // a door's edge seen earlier where the odometry misplaced it: 1 m ahead, in the doorway
  m.add(Points{Vec2(1.0, 0.0), Vec2(-1.0, 0.0), Vec2(0.0, 1.0)}, 0.0);
  // now the laser, at the origin, sees a wall 3 m ahead through the ghost, nothing behind
  // (out of its view), and the point to the left where it was
  m.add(Points{Vec2(3.0, 0.0), Vec2(0.0, 1.08)}, 1.0, Vec2(0.0, 0.0));
  const auto w = m.within(Vec2(0.0, 0.0), 5.0);
  auto has = [&](const Vec2& q) {
    for (const auto& p : w)
      if ((p - q).norm() < 1e-9) return true;
    return false;
  };
  EXPECT_FALSE(has(Vec2(1.0, 0.0))) << "seen through: forgotten";
  EXPECT_TRUE(has(Vec2(-1.0, 0.0))) << "a direction the scan has no point in: kept";
  EXPECT_TRUE(has(Vec2(0.0, 1.0))) << "as far as what the scan sees there (within the margin): kept";
  EXPECT_TRUE(has(Vec2(3.0, 0.0)));
}
