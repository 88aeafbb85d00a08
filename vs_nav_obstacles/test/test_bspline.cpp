#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "vs_nav_obstacles/bspline.h"

using namespace vs_nav_obstacles;

namespace {

Points randomVertices(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> U(-0.4, 0.4);
  Points v;
  for (int i = 0; i < n; ++i) v.emplace_back(0.5 * i + U(rng), std::sin(0.7 * i) + U(rng));
  return v;
}

const Points kSquare = {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)};  // §2.4.2.2

}  // namespace

TEST(BSpline, InterpolatesEveryVertex) {
  std::mt19937 rng(1);
  for (int n : {1, 2, 3, 4, 7, 20, 100}) {
    const Points v = randomVertices(rng, n);
    const BSpline s = BSpline::interpolate(v);
    ASSERT_EQ(s.segments(), n - 1);
    for (int i = 0; i < n; ++i) EXPECT_LT((s.point(i) - v[i]).norm(), 1e-9) << n << " " << i;
  }
}

TEST(BSpline, ThomasSolutionEqualsTheDenseSolveOf26) {
  std::mt19937 rng(2);
  const Points S = randomVertices(rng, 12);
  const BSpline s = BSpline::interpolate(S);
  const int n = 11;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);  // (2.7)
  M(0, 0) = M(n, n) = 1;
  for (int i = 1; i < n; ++i) M(i, i - 1) = 1.0 / 6, M(i, i) = 2.0 / 3, M(i, i + 1) = 1.0 / 6;
  Eigen::MatrixXd Sm(n + 1, 2);
  for (int i = 0; i <= n; ++i) Sm.row(i) = S[i].transpose();
  const Eigen::MatrixXd B = M.fullPivLu().solve(Sm);
  for (int i = 0; i <= n; ++i) EXPECT_LT((s.controlPoints()[i] - B.row(i).transpose()).norm(), 1e-12);
}

TEST(BSpline, IsC2AtTheJointsAndRelaxedAtTheEnds) {
  std::mt19937 rng(3);
  const BSpline s = BSpline::interpolate(randomVertices(rng, 9));
  const double h = 1e-7;
  for (int i = 1; i < s.segments(); ++i) {
    // left limit (piece i-1 at u -> 1) vs the joint value (piece i at u = 0)
    EXPECT_LT((s.derivative(i - h) - s.derivative(i)).norm(), 1e-5) << i;
    EXPECT_LT((s.secondDerivative(i - h) - s.secondDerivative(i)).norm(), 1e-5) << i;
    EXPECT_LT((s.point(i - h) - s.point(i)).norm(), 1e-6) << i;
  }
  EXPECT_LT(s.secondDerivative(0).norm(), 1e-9);
  EXPECT_LT(s.secondDerivative(s.segments()).norm(), 1e-9);
}

TEST(BSpline, DerivativesAgreeWithFiniteDifferences) {
  std::mt19937 rng(4);
  const BSpline s = BSpline::interpolate(randomVertices(rng, 6));
  for (double t : {0.3, 1.7, 2.5, 4.9}) {
    const double h = 1e-6;
    EXPECT_LT((s.derivative(t) - (s.point(t + h) - s.point(t - h)) / (2 * h)).norm(), 1e-6);
    EXPECT_LT((s.secondDerivative(t) - (s.derivative(t + h) - s.derivative(t - h)) / (2 * h)).norm(), 1e-5);
  }
}

TEST(BSpline, CurvatureSignAndValue) {
  // vertices on a circle of radius 2 counter-clockwise: curvature ~ +1/2 in the middle
  Points v;
  for (int i = 0; i <= 12; ++i) v.emplace_back(2 * std::cos(i * M_PI / 12), 2 * std::sin(i * M_PI / 12));
  const BSpline s = BSpline::interpolate(v);
  EXPECT_NEAR(s.curvature(6.0), 0.5, 0.01);
  Points r(v.rbegin(), v.rend());
  EXPECT_NEAR(BSpline::interpolate(r).curvature(6.0), -0.5, 0.01);
  EXPECT_NEAR(BSpline::interpolate({Vec2(0, 0), Vec2(1, 0)}).curvature(0.5), 0.0, 1e-12);
}

TEST(BSpline, ProjectionMatchesBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-3, 6);
  for (int trial = 0; trial < 50; ++trial) {
    const BSpline s = BSpline::interpolate(randomVertices(rng, 2 + trial % 9));
    for (int q = 0; q < 20; ++q) {
      const Vec2 p(U(rng), U(rng) * 0.6);
      const CurveProjection pr = s.project(p);
      double best = 1e9;
      const int N = 20000 * s.segments();
      for (int k = 0; k <= N; ++k) best = std::min(best, (s.point(double(k) * s.segments() / N) - p).norm());
      EXPECT_LE(pr.distance, best + 1e-9);
      EXPECT_NEAR(pr.distance, best, 1e-5) << trial << " " << q;
      EXPECT_NEAR((s.point(pr.t) - pr.point).norm(), 0.0, 1e-12);
    }
  }
}

TEST(BSpline, PathErrorsSignsOnTheThesisSquare) {
  const BSpline s = BSpline::interpolate(kSquare);
  // below the bottom edge (y ~ -1), moving +x along it: the curve is on the robot's left
  {
    const PathErrors e = s.pathErrors({0.0, -1.5, 0.0});
    EXPECT_EQ(e.direction, 1);
    EXPECT_LT(e.delta_obs, 0.0);  // the robot is right of the curve as it moves
    EXPECT_NEAR(std::abs(e.delta_obs), e.projection.distance, 1e-12);
    EXPECT_NEAR(e.alpha_obs, -std::atan2(e.projection.tangent.y(), e.projection.tangent.x()), 1e-9);
    EXPECT_GT(e.chi_obs, 0.0);  // the square is traversed counter-clockwise: it turns left
  }
  // same place, moving -x: direction flips, the curve is now on the robot's right
  {
    const PathErrors e = s.pathErrors({0.0, -1.5, M_PI});
    EXPECT_EQ(e.direction, -1);
    EXPECT_GT(e.delta_obs, 0.0);
    EXPECT_LT(e.chi_obs, 0.0);
  }
  // heading 30 degrees off the tangent
  {
    const PathErrors e = s.pathErrors({0.0, -1.5, 0.0});
    const double th = std::atan2(e.projection.tangent.y(), e.projection.tangent.x());
    const PathErrors f = s.pathErrors({0.0, -1.5, th + 0.5});
    EXPECT_NEAR(f.alpha_obs, 0.5, 1e-9);
  }
}

TEST(BSpline, EnvelopesAreAtTheirDistanceOnTheChosenSide) {
  const BSpline s = BSpline::interpolate(kSquare);
  for (double d : {0.3, 0.6}) {
    // the square's vertices are counter-clockwise: its outside is on the right (-1)
    const Points env = envelope(s, d, -1.0, 20);
    int checked = 0;
    for (const auto& p : env) {
      const CurveProjection pr = s.project(p);
      EXPECT_NEAR(pr.distance, d, 2e-3);
      if (pr.t > 0.05 && pr.t < s.segments() - 0.05) {
        EXPECT_LT(pr.side, 0.0);
        ++checked;
      }
    }
    EXPECT_GT(checked, 40);
  }
}
