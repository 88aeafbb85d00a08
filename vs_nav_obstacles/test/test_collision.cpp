#include <random>

#include <gtest/gtest.h>

#include "vs_nav_obstacles/collision.h"

using namespace vs_nav_obstacles;

TEST(Collision, StraightIntoAWallAtTheExpectedTime) {
  Points wall;
  for (int i = -20; i <= 20; ++i) wall.emplace_back(2.0, 0.05 * i);
  const auto pred = predictCollision(
      {wall}, Pose2D{}, [](const Pose2D&, double, double& v, double& w) { v = 0.5, w = 0; }, 5.0, 0.05, 0.3);
  ASSERT_TRUE(pred.collides);
  // contact when x + 0.3 >= 2.0: t = 1.7 / 0.5 = 3.4 s
  EXPECT_NEAR(pred.time, 3.4, 0.05 + 1e-9);
  EXPECT_EQ(pred.obstacle, 0);
  const auto miss = predictCollision(
      {wall}, Pose2D{}, [](const Pose2D&, double, double& v, double& w) { v = 0.5, w = 0; }, 3.0, 0.05, 0.3);
  EXPECT_FALSE(miss.collides);
  EXPECT_EQ(miss.steps, 61);
}

TEST(Collision, AgreesWithBruteForceOnRandomTrajectories) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(-3, 3), V(0.0, 0.6), W(-1.2, 1.2);
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Points> obs(3);
    for (auto& o : obs) {
      const Vec2 c(U(rng), U(rng));
      for (int k = 0; k < 15; ++k) o.push_back(c + Vec2(0.3 * std::cos(k * 0.4), 0.3 * std::sin(k * 0.4)));
    }
    const double v0 = V(rng), w0 = W(rng), w1 = W(rng);
    // a controller that depends on pose and time (as the navigator's does)
    const VelocityFunction f = [&](const Pose2D& p, double t, double& v, double& w) {
      v = v0;
      w = t < 1.5 ? w0 : w1 + 0.1 * p.y;
    };
    const auto pred = predictCollision(obs, Pose2D{}, f, 4.0, 0.1, 0.3);
    // brute force: the same roll-out, every point, no boxes
    bool coll = false;
    double when = 0;
    Pose2D p{};
    for (int k = 0; k <= 40 && !coll; ++k) {
      for (const auto& o : obs)
        for (const auto& q : o)
          if ((q - Vec2(p.x, p.y)).norm() <= 0.3) coll = true;
      if (coll) {
        when = k * 0.1;
        break;
      }
      double v, w;
      f(p, k * 0.1, v, w);
      p = unicycleStep(p, v, w, 0.1);
    }
    ASSERT_EQ(pred.collides, coll) << trial;
    if (coll) {
      EXPECT_NEAR(pred.time, when, 1e-9);
      ++hits;
    }
  }
  EXPECT_GT(hits, 30);
  EXPECT_LT(hits, 270);
}

TEST(Collision, BadCommandsAndArgumentsCountAsCollisions) {
  const std::vector<Points> none;
  EXPECT_TRUE(predictCollision(none, Pose2D{}, [](const Pose2D&, double, double& v, double& w) { v = NAN, w = 0; }, 1.0,
                               0.1, 0.3)
                  .collides);
  EXPECT_TRUE(predictCollision(none, Pose2D{}, [](const Pose2D&, double, double& v, double& w) { v = 0, w = 0; }, 1.0,
                               0.0, 0.3)
                  .collides);
  EXPECT_FALSE(predictCollision(none, Pose2D{}, [](const Pose2D&, double, double& v, double& w) { v = 1, w = 0; }, 1.0,
                                0.1, 0.3)
                   .collides);
}
