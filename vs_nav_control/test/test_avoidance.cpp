// The closed-loop simulation of thesis §2.4.2.2: a straight line x = 0 followed at
// v = 0.2 m/s with Ts = 100 ms, an obstacle on it whose boundary is the B-spline through
// (-1,-1), (1,-1), (1,1), (-1,1); the laser sees it through the whole obstacle core.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "vs_nav_control/avoidance_supervisor.h"
#include "vs_nav_control/harness.h"

using namespace vs_nav_control;
using vs_nav_obstacles::BSpline;
using vs_nav_obstacles::Points;
using vs_nav_obstacles::testing::Scene;

namespace {

/// The obstacle's boundary: the B-spline through the thesis's four points, closed (back
/// to the first point).
BSpline thesisSpline() { return BSpline::interpolate(Points{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}}); }

Scene thesisObstacle() {
  const Points p = thesisSpline().sample(40);
  Scene scene;
  scene.polyline(std::vector<Vec2>(p.begin(), p.end()));
  return scene;
}

struct LineRun {
  double min_distance = 1e9;  ///< robot centre to the true boundary
  double final_x = 0, final_heading_error = 0;
  int starts = 0, ends = 0;
  int w_sign_changes = 0;
  double max_dw = 0;          ///< largest change of ω between two cycles
  int lambda_on = 0;          ///< cycles with λ > 0
  bool passed = false;        ///< got beyond the obstacle
  bool clockwise = false;
};

/// `sensed`: the laser sees the obstacle through the obstacle core (a new spline every
/// scan); otherwise the navigator is given the thesis's spline itself, as in §2.4.2.2.
LineRun followLine(AvoidanceMethod method, Switching switching, double x0 = 0.0, bool sensed = true) {
  SupervisorParams sp;
  sp.avoidance.method = method;
  sp.avoidance.switching = switching;
  sp.avoidance.v = 0.2;
  AvoidanceSupervisor sup(sp);
  harness::HarnessParams hp;
  hp.laser.noise = 0.005;
  harness::Harness h(thesisObstacle(), harness::Poster{}, Pose2D{}, CameraMount{}, sp.robot_radius, hp);
  // the goal-driven task: the line x = 0 heading +y, (2.11) with χ = 0
  const double v = 0.2, k = 1.0;
  const Pose2D line{0.0, -10.0, M_PI / 2};
  auto lineCommand = [&](const Pose2D& q) { return Command{v, virtualLineOmega(line, q, v, k)}; };

  LineRun r;
  const BSpline exact = thesisSpline();
  Pose2D pose{x0, -3.0, M_PI / 2};
  const double Ts = 0.1;
  double last_w = 0;
  int last_sign = 0;
  for (int i = 0; i < 1600 && pose.y < 14.0; ++i) {
    const ObstacleObservation o = sensed ? h.sense(pose, i * Ts) : ObstacleObservation{};
    // the models in the world frame (odometry is exact here)
    std::vector<ObstacleModel> world;
    if (!sensed) {
      ObstacleModel m;
      m.spline = thesisSpline();
      m.points = m.spline.sample(20);
      world.push_back(m);
    }
    for (const auto& m : o.obstacles) {
      ObstacleModel w;
      const double c = std::cos(pose.theta), s = std::sin(pose.theta);
      auto tf = [&](const Vec2& q) { return Vec2(pose.x + c * q.x() - s * q.y(), pose.y + s * q.x() + c * q.y()); };
      for (const auto& q : m.points) w.points.push_back(tf(q));
      Points knots;
      for (const auto& q : m.spline.vertices()) knots.push_back(tf(q));
      w.spline = BSpline::interpolate(knots);
      world.push_back(w);
    }
    const auto out = sup.update(world, pose, lineCommand(pose), [&](const Pose2D& q, double) { return lineCommand(q); },
                                true, M_PI / 2);
    r.starts += out.started;
    r.ends += out.ended;
    if (out.started) r.clockwise = out.clockwise;
    if (out.lambda > 0) ++r.lambda_on;
    const Command c = out.command;
    r.max_dw = std::max(r.max_dw, std::abs(c.w - last_w));
    last_w = c.w;
    const int sign = c.w > 0.05 ? 1 : (c.w < -0.05 ? -1 : 0);
    if (sign != 0) {
      if (last_sign != 0 && sign != last_sign) ++r.w_sign_changes;
      last_sign = sign;
    }
    pose = vs_nav_obstacles::unicycleStep(pose, c.v, std::clamp(c.w, -1.0, 1.0), Ts);
    r.min_distance = std::min(r.min_distance, sensed ? h.scene().distance(Vec2(pose.x, pose.y))
                                                     : exact.project(Vec2(pose.x, pose.y)).distance);
  }
  r.passed = pose.y >= 14.0;
  std::printf("sensed %d method %d switching %d x0 %.1f: min %.3f final_x %.3f head %.3f signs %d maxdw %.3f starts %d ends %d\n",
                int(sensed), int(method), int(switching), x0, r.min_distance, pose.x, r.final_heading_error, r.w_sign_changes, r.max_dw,
                r.starts, r.ends);
  r.final_x = pose.x;
  r.final_heading_error = std::abs(wrapAngle(pose.theta - M_PI / 2));
  return r;
}

void expectGoodAvoidance(const LineRun& r, double min_distance, int max_sign_changes) {
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.starts, 1);
  EXPECT_EQ(r.ends, 1);
  EXPECT_GE(r.min_distance, min_distance);
  EXPECT_LT(std::abs(r.final_x), 0.03);  // back on the line
  EXPECT_LT(r.final_heading_error, 0.03);
  EXPECT_LE(r.w_sign_changes, max_sign_changes);  // no oscillation of ω
  EXPECT_GT(r.lambda_on, 10);
}

constexpr double kD0 = 0.5;

}  // namespace

// The thesis's set-up: the navigator is given the obstacle's spline itself. Clearance
// ≥ d0 − 2 cm, back on the line, ω without oscillation.
TEST(Section2422, ThesisSplineGivenDirectly) {
  for (auto sw : {Switching::kSmooth, Switching::kDirect}) {
    SCOPED_TRACE(int(sw));
    expectGoodAvoidance(followLine(AvoidanceMethod::kPathFollowing, sw, 0.0, false), kD0 - 0.02, 4);
  }
  expectGoodAvoidance(followLine(AvoidanceMethod::kPotentialField, Switching::kSmooth, 0.0, false), kD0 - 0.02, 4);
}

// The same obstacle seen by the laser (5 mm noise) through the obstacle core, a new spline
// every scan: the model itself is ~1 cm off the surface, so 1 cm more is allowed.
TEST(Section2422, PathFollowingSmoothSwitching) {
  const auto r = followLine(AvoidanceMethod::kPathFollowing, Switching::kSmooth);
  expectGoodAvoidance(r, kD0 - 0.03, 4);
  EXPECT_LT(r.max_dw, 0.4);  // no jump of ω (direct switching jumps by up to w_max)
}

TEST(Section2422, PathFollowingDirectSwitching) {
  expectGoodAvoidance(followLine(AvoidanceMethod::kPathFollowing, Switching::kDirect), kD0 - 0.03, 4);
}

TEST(Section2422, PotentialField) {
  // the force's direction (2.18) carries the tangent's noise: ω jitters around its mean
  // (±0.15 rad/s) — more sign changes, no drift
  expectGoodAvoidance(followLine(AvoidanceMethod::kPotentialField, Switching::kSmooth), kD0 - 0.03, 16);
}

TEST(Section2422, OffsetStartsComeBackToTheLine) {
  for (double x0 : {-0.3, 0.3}) {
    SCOPED_TRACE(x0);
    expectGoodAvoidance(followLine(AvoidanceMethod::kPathFollowing, Switching::kSmooth, x0), kD0 - 0.03, 6);
  }
}

TEST(Supervisor, NoObstacleNoAvoidance) {
  AvoidanceSupervisor sup{SupervisorParams{}};
  const auto out = sup.update({}, Pose2D{}, Command{0.2, 0.1}, [](const Pose2D&, double) { return Command{0.2, 0.1}; },
                              true, 0.0);
  EXPECT_FALSE(out.active);
  EXPECT_FALSE(out.prediction.collides);
  EXPECT_DOUBLE_EQ(out.command.v, 0.2);
  EXPECT_DOUBLE_EQ(out.command.w, 0.1);
  EXPECT_GE(out.predicted.size(), 15u);  // horizon / dt poses
}

TEST(Supervisor, TheWayRoundIsFixedAtTheStart) {
  // a wall across the path, approached heading slightly left: the robot goes left along
  // it (+y) with the wall on its right — clockwise — and keeps that way round
  SupervisorParams sp;
  AvoidanceSupervisor sup(sp);
  ObstacleModel wall;
  for (int i = 0; i <= 20; ++i) wall.points.emplace_back(1.0, -1.0 + 0.1 * i);
  wall.spline = BSpline::interpolate(Points{{1.0, -1.0}, {1.0, 1.0}});
  auto go = [](const Pose2D&, double) { return Command{0.3, 0.0}; };
  auto out = sup.update({wall}, Pose2D{0, 0, 0.2}, Command{0.3, 0.0}, go, true, 0.0);
  ASSERT_TRUE(out.started);
  EXPECT_TRUE(out.clockwise);
  out = sup.update({wall}, Pose2D{0.1, 0.02, 0.25}, Command{0.3, 0.0}, go, true, 0.0);
  EXPECT_TRUE(out.active);
  EXPECT_TRUE(out.clockwise);
  // heading slightly right instead: counter-clockwise
  AvoidanceSupervisor other(sp);
  out = other.update({wall}, Pose2D{0, 0, -0.2}, Command{0.3, 0.0}, go, true, 0.0);
  ASSERT_TRUE(out.started);
  EXPECT_FALSE(out.clockwise);
}

TEST(Supervisor, AHitOnRememberedPointsStartsTheAvoidanceOfTheModelSeenNow) {
  // two_obstacles run 7: after a long detour odometry drift had put the remembered points of
  // a box a few cm in front of the ones seen now; the roll-out hit those first, they have no
  // model, and no avoidance began: the robot stood at the emergency stop
  SupervisorParams sp;
  ObstacleModel wall;
  for (int i = 0; i <= 20; ++i) wall.points.emplace_back(1.0, -1.0 + 0.1 * i);
  wall.spline = BSpline::interpolate(Points{{1.0, -1.0}, {1.0, 1.0}});
  Points remembered;
  for (int i = 0; i <= 20; ++i) remembered.emplace_back(0.93, -1.0 + 0.1 * i);  // 7 cm of drift
  auto go = [](const Pose2D&, double) { return Command{0.3, 0.0}; };
  AvoidanceSupervisor sup(sp);
  const auto out = sup.update({wall}, Pose2D{0, 0, 0.2}, Command{0.3, 0.0}, go, true, 0.0, 0.1, &remembered);
  ASSERT_TRUE(out.prediction.collides);
  EXPECT_EQ(out.prediction.obstacle, 1);  // the remembered set was hit first
  EXPECT_TRUE(out.started);
  EXPECT_EQ(out.obstacle, 0);
  // remembered points with no model near them start nothing (they hold the end only)
  Points alone;
  for (int i = 0; i <= 20; ++i) alone.emplace_back(0.9, -3.0 + 0.1 * i);
  AvoidanceSupervisor other(sp);
  const auto none = other.update({wall}, Pose2D{0, -2.0, 0.0}, Command{0.3, 0.0}, go, true, 0.0, 0.1, &alone);
  EXPECT_TRUE(none.prediction.collides);
  EXPECT_FALSE(none.started);
}

TEST(Supervisor, TheWayRoundAvoidsAnEndThatLeavesNoPassage) {
  // a wall across the way; the robot heading slightly left would go round its upper end,
  // but a room's wall runs 0.4 m beyond that end (less than ξ0 + the robot's clearance):
  // the other way. With that end open (the room's wall 1.2 m off), the heading's way
  SupervisorParams sp;
  ObstacleModel wall;
  for (int i = 0; i <= 40; ++i) wall.points.emplace_back(1.0, -2.0 + 0.1 * i);
  wall.spline = BSpline::interpolate(Points{{1.0, -2.0}, {1.0, 2.0}});
  auto go = [](const Pose2D&, double) { return Command{0.3, 0.0}; };
  for (const double room_y : {2.4, 3.2}) {
    ObstacleModel room;
    for (int i = 0; i <= 60; ++i) room.points.emplace_back(-1.0 + 0.1 * i, room_y);
    room.spline = BSpline::interpolate(Points{{-1.0, room_y}, {5.0, room_y}});
    AvoidanceSupervisor sup(sp);
    AvoidanceSupervisor alone(sp);
    const auto out = sup.update({wall, room}, Pose2D{0, 0, 0.2}, Command{0.3, 0.0}, go, true, 0.0);
    const auto ref = alone.update({wall}, Pose2D{0, 0, 0.2}, Command{0.3, 0.0}, go, true, 0.0);
    ASSERT_TRUE(out.started);
    ASSERT_TRUE(ref.started);
    SCOPED_TRACE(room_y);
    EXPECT_EQ(out.way_reversed, room_y < 3.0);
    EXPECT_EQ(out.clockwise != ref.clockwise, room_y < 3.0);
    EXPECT_FALSE(ref.way_reversed);
  }
}

TEST(Supervisor, TheAvoidanceIsHandedOverToTheObstacleThatBlocksTheWayOut) {
  // following a wall on the robot's left (counter-clockwise) with the goal-driven command
  // turning right, away from it, (2.15) holds; a second wall ahead still blocks the
  // goal-driven roll-out: that wall's avoidance begins. (The walls are 0.73 m apart, a
  // passage: walls that meet, or leave no passage, are one obstacle, an L.)
  SupervisorParams sp;
  ObstacleModel first, second;
  for (int i = 0; i <= 14; ++i) first.points.emplace_back(-1.0 + 0.1 * i, 0.6);
  first.spline = BSpline::interpolate(Points{{-1.0, 0.6}, {0.4, 0.6}});
  for (int i = 0; i <= 14; ++i) second.points.emplace_back(1.1, -1.0 + 0.1 * i);
  second.spline = BSpline::interpolate(Points{{1.1, -1.0}, {1.1, 0.4}});
  auto go = [](const Pose2D&, double) { return Command{0.3, -0.05}; };
  AvoidanceSupervisor sup(sp);
  // begin on the first wall (the only one seen), then the second appears
  auto out = sup.update({first}, Pose2D{-0.6, 0.3, 0.6}, Command{0.3, -0.05}, go, true, 0.0);
  ASSERT_TRUE(out.started);
  EXPECT_FALSE(out.clockwise);
  out = sup.update({first, second}, Pose2D{0.0, 0.1, 0.0}, Command{0.3, -0.05}, go, true, 0.0);
  EXPECT_TRUE(out.handed_over);
  EXPECT_TRUE(out.active);
  EXPECT_EQ(out.obstacle, 1);
  EXPECT_EQ(sup.episodes(), 2);
}
