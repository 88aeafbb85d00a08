#include <random>

#include <gtest/gtest.h>

#include "vs_nav_obstacles/chains.h"

using namespace vs_nav_obstacles;

namespace {

Points line(const Vec2& a, const Vec2& b, int n) {
  Points p;
  for (int i = 0; i < n; ++i) p.push_back(a + (b - a) * (double(i) / (n - 1)));
  return p;
}

Points concat(Points a, const Points& b) {
  a.insert(a.end(), b.begin() + 1, b.end());
  return a;
}

double maxDeviation(const Points& pts, const Points& chain) {
  double worst = 0;
  for (const auto& p : pts) {
    double best = 1e9;
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const Vec2 e = chain[i + 1] - chain[i];
      const double u = std::clamp((p - chain[i]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (chain[i] + u * e - p).norm());
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

TEST(SplitAndMerge, LShapeGivesThreeVertices) {
  const Points pts = concat(line({2, 1}, {2, -1}, 41), line({2, -1}, {4, -1}, 41));
  const auto v = splitAndMerge(pts, 0.02);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0], 0);
  EXPECT_EQ(v[1], 40);
  EXPECT_EQ(v[2], 80);
}

TEST(SplitAndMerge, EveryPointWithinTheThresholdOfTheChain) {
  std::mt19937 rng(4);
  std::normal_distribution<double> N(0, 0.01);
  Points pts;
  for (int i = 0; i <= 300; ++i) {
    const double a = -1.2 + 2.4 * i / 300;
    pts.push_back(Vec2(3 + 0.8 * std::cos(3 * a), 2.5 * std::sin(a)) + Vec2(N(rng), N(rng)));
  }
  for (double th : {0.02, 0.05, 0.1}) {
    const auto v = splitAndMerge(pts, th);
    Points chain;
    for (int i : v) chain.push_back(pts[i]);
    EXPECT_LE(maxDeviation(pts, chain), th + 1e-12) << th;
    EXPECT_EQ(v.front(), 0);
    EXPECT_EQ(v.back(), 300);
  }
  EXPECT_EQ(splitAndMerge(Points{}, 0.1).size(), 0u);
  EXPECT_EQ(splitAndMerge(Points{Vec2(1, 1)}, 0.1).size(), 1u);
}

TEST(SplitAndMerge, MergeStepRemovesNeedlessVertices) {
  // a straight line with one tiny bump: the split can take the bump, the merge removes it
  Points pts = line({1, -1}, {1, 1}, 101);
  pts[30].x() += 0.015;
  const auto v = splitAndMerge(pts, 0.02);
  EXPECT_EQ(v.size(), 2u);
}

TEST(SplitAndMerge, LeastSquaresRefinementFindsTheCorner) {
  // a noisy L: the refined corner (intersection of the fitted lines) is on average closer
  // to the true corner than the data vertex split-and-merge picked
  double raw_sum = 0, ref_sum = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> N(0, 0.006);
    Points pts = concat(line({2, 1}, {2, -1}, 81), line({2, -1}, {4, -1}, 81));
    for (auto& p : pts) p += Vec2(N(rng), N(rng));
    const auto v = splitAndMerge(pts, 0.04);
    ASSERT_EQ(v.size(), 3u);
    const Points refined = refineChain(pts, v, 0.04);
    raw_sum += (pts[v[1]] - Vec2(2, -1)).norm();
    ref_sum += (refined[1] - Vec2(2, -1)).norm();
    EXPECT_LT((refined[1] - Vec2(2, -1)).norm(), 0.01) << seed;
  }
  EXPECT_LT(ref_sum, 0.6 * raw_sum);
}

TEST(ConvexChain, UShapeOpeningTowardsTheRobotIsBridged) {
  // U seen from the origin: arms towards the robot, bottom farther away
  const Points u = concat(concat(line({1.5, 0.6}, {2.5, 0.6}, 30), line({2.5, 0.6}, {2.5, -0.6}, 30)),
                          line({2.5, -0.6}, {1.5, -0.6}, 30));
  // in scan order (counter-clockwise from the laser): the right arm first
  Points pts(u.rbegin(), u.rend());
  const Vec2 robot(0, 0);
  const auto v = convexChain(pts, robot, 0.02);
  Points chain;
  for (int i : v) chain.push_back(pts[i]);
  EXPECT_TRUE(isConvexFrom(chain, robot));
  // the polygonal chain of the same points has concave vertices (the U's inner corners)
  Points poly;
  for (int i : splitAndMerge(pts, 0.02)) poly.push_back(pts[i]);
  EXPECT_FALSE(isConvexFrom(poly, robot));
  // the bridge joins the tips: no convex vertex lies deeper than the tips
  for (const auto& p : chain) EXPECT_LE(p.x(), 1.5 + 1e-9);
  EXPECT_NEAR(chain.front().x(), 1.5, 1e-9);
  EXPECT_NEAR(chain.back().x(), 1.5, 1e-9);
}

TEST(ConvexChain, BoxCornerOnKeepsTheCorner) {
  // corner pointing at the robot at (2, 0), faces receding at 45 degrees
  const Points pts = concat(line({2.5, -0.5}, {2, 0}, 30), line({2, 0}, {2.5, 0.5}, 30));
  const auto v = convexChain(pts, Vec2::Zero(), 0.02);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR((pts[v[1]] - Vec2(2, 0)).norm(), 0.0, 1e-9);
}

TEST(ConvexChain, NoConcaveVertexOnRandomClusters) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  for (int trial = 0; trial < 200; ++trial) {
    Points pts;
    const int n = 20 + trial % 50;
    for (int i = 0; i < n; ++i) {
      const double a = -0.8 + 1.6 * i / (n - 1);
      const double r = 3.0 + U(rng) + 0.5 * std::sin(5 * a + trial);
      pts.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    const auto v = convexChain(pts, Vec2::Zero(), 0.01 * (trial % 5));
    Points chain;
    for (int i : v) chain.push_back(pts[i]);
    ASSERT_TRUE(isConvexFrom(chain, Vec2::Zero())) << trial;
    EXPECT_EQ(v.front(), 0);
    EXPECT_EQ(v.back(), n - 1);
  }
}

TEST(ConvexHull, RandomPointsAreAllInsideAndEveryVertexTurnsLeft) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int trial = 0; trial < 100; ++trial) {
    Points pts;
    for (int i = 0; i < 3 + trial; ++i) pts.emplace_back(U(rng), U(rng));
    const Points h = convexHull(pts);
    ASSERT_GE(h.size(), 3u) << trial;
    for (std::size_t i = 0; i < h.size(); ++i)
      EXPECT_GT(cross(h[i], h[(i + 1) % h.size()], h[(i + 2) % h.size()]), 0.0) << trial;  // counter-clockwise, no collinear vertex
    for (const auto& p : pts) {
      // every point inside or on the hull: not strictly outside any edge
      for (std::size_t i = 0; i < h.size(); ++i) EXPECT_GE(cross(h[i], h[(i + 1) % h.size()], p), -1e-12);
    }
  }
}

TEST(ConvexHull, AUIsClosedByItsOpeningAndTheInsideIsInside) {
  // the U of the bridged-chain test: its hull is the rectangle, the opening an edge of it
  const Points u = concat(concat(line({1.5, 0.6}, {2.5, 0.6}, 30), line({2.5, 0.6}, {2.5, -0.6}, 30)),
                          line({2.5, -0.6}, {1.5, -0.6}, 30));
  const Points h = convexHull(u);
  ASSERT_EQ(h.size(), 4u);
  EXPECT_TRUE(insideConvex(h, Vec2(2.0, 0.0)));          // between the arms
  EXPECT_TRUE(insideConvex(h, Vec2(2.0, 0.0), 0.45));    // 0.5 from the nearest edges
  EXPECT_FALSE(insideConvex(h, Vec2(2.0, 0.0), 0.55));
  EXPECT_FALSE(insideConvex(h, Vec2(1.0, 0.0)));         // in front of the opening
  EXPECT_FALSE(insideConvex(h, Vec2(2.0, 0.6)));         // on an arm: not strictly inside
  // degenerate inputs
  EXPECT_EQ(convexHull(Points{}).size(), 0u);
  EXPECT_EQ(convexHull(Points{{1, 1}, {1, 1}}).size(), 1u);
  EXPECT_FALSE(insideConvex(convexHull(line({0, 0}, {1, 0}, 10)), Vec2(0.5, 0.0)));  // collinear: no inside
}
