// A concave obstacle — a bay of three boxes or a U, opening towards the robot — right
// between the start and the goal, the goal behind it: one way round, not a loop of
// avoidance, re-acquisition and approach back into the same obstacle.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>

#include "vs_nav_control/harness.h"
#include "vs_nav_control/navigator.h"

using namespace vs_nav_control;
using vs_nav_obstacles::testing::Scene;

namespace {

// the geometry: the poster 7.4 m from the start, the goal 2.6 m behind the bay
constexpr double kPosterX = 7.4;
const Pose2D kGoal{kPosterX - 1.44, 0.0, 0.0};
const double kBayBack = kGoal.x - 2.6;   // the bay's back, x
constexpr double kThickness = 0.15;         // m, the boxes' and the U's walls

Scene hall() {
  Scene s;
  s.polyline({{-1.5, -3.0}, {kPosterX + 0.06, -3.0}, {kPosterX + 0.06, 3.0}, {-1.5, 3.0}, {-1.5, -3.0}});
  return s;
}

harness::Poster poster() {
  harness::Poster p;
  p.center = Vec3(kPosterX, 0.0, 0.9);
  p.width = 1.0;
  p.height = 0.75;
  return p;
}

/// Three boxes: the back at kBayBack, arms `depth` m deep towards the robot, `width` m apart
/// (inside); `boxes` false: one U-shaped polyline of the same size (no gaps at the corners).
Scene withBay(double depth, double width, bool boxes) {
  Scene s = hall();
  const double half = width / 2 + kThickness / 2;
  const double front = kBayBack - depth;
  if (boxes) {
    s.box({kBayBack + kThickness / 2, 0.0}, kThickness, width + 2 * kThickness);
    s.box({front + depth / 2, half}, depth, kThickness);
    s.box({front + depth / 2, -half}, depth, kThickness);
  } else {
    s.polyline({{front, half}, {kBayBack, half}, {kBayBack, -half}, {front, -half}});
  }
  return s;
}

struct Case {
  double depth, width;
  bool boxes;
};

harness::RunResult run(const Scene& s, const Pose2D& start, unsigned seed) {
  const NavigatorParams np = harness::defaultNavigatorParams();
  Navigator nav(np);
  harness::HarnessParams hp;
  hp.laser.noise = 0.01;
  hp.laser.seed = seed;
  hp.max_time = 400;
  if (std::getenv("VS_NAV_TRACE")) hp.keep_trace = true;  // prints the run, for debugging
  harness::Harness h(s, poster(), kGoal, np.mount, np.safety.robot_radius, hp);
  const auto r = h.run(nav, start);
  harness::printTrace(r, "", 5);
  return r;
}

std::string describe(const harness::RunResult& r) {
  std::ostringstream os;
  for (const auto& t : r.transitions) os << " [" << t.stamp << " " << toString(t.to) << ": " << t.cause << "]";
  os << " final err " << r.position_error << " m, t " << r.time << " s, path " << r.path_length << " m";
  return os.str();
}

/// The way round: start → past the arm's tip → past the back's corner, d0 off the walls;
/// returns its length and, in `exit`, where it leaves the bay behind (facing the goal).
double detourLength(const Pose2D& start, const Case& c, double d0, Pose2D* exit) {
  const double y = c.width / 2 + kThickness + d0;
  const Vec2 a(kBayBack - c.depth - d0, y), b(kBayBack + kThickness + d0, y), s(start.x, start.y);
  *exit = Pose2D{b.x(), b.y(), std::atan2(kGoal.y - b.y(), kGoal.x - b.x())};
  return (a - s).norm() + (b - a).norm();
}

}  // namespace

TEST(ConcaveObstacle, OneWayRoundABayOrAU) {
  // depths and widths about the (1.2 m deep, 1.8 m apart), random starts: no
  // collision, the goal reached, at most 2 avoidance episodes of the bay (the second when
  // the first ends beside it and the approach swings back: it goes round the same side),
  // and no more than twice the time of the way round at the avoidance's speed plus the
  // same goal with nothing in the way from where the way round leaves the bay (an approach
  // from the side ends in the positioning's sideways manoeuvres: that is not the loop's)
  const NavigatorParams np = harness::defaultNavigatorParams();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int runs = 0, one_episode = 0;
  std::vector<Case> cases{Case{0.8, 1.8, true}, Case{1.2, 1.8, true}, Case{1.6, 1.8, true}, Case{1.2, 1.2, true},
                          Case{1.2, 2.4, true}, Case{1.2, 1.8, false}, Case{1.6, 2.4, false}};
  if (const char* only = std::getenv("VS_NAV_CASE")) cases = {cases.at(std::size_t(std::atoi(only)))};
  for (const Case c : cases) {
    for (int k = 0; k < 2; ++k) {
      Pose2D start{0.2 * U(rng), 0.2 * U(rng), 5 * M_PI / 180 * U(rng)};
      if (const char* at = std::getenv("VS_NAV_START")) std::sscanf(at, "%lf,%lf,%lf", &start.x, &start.y, &start.theta);
      const unsigned seed = std::getenv("VS_NAV_SEED") ? unsigned(std::atoi(std::getenv("VS_NAV_SEED"))) : unsigned(100 + runs);
      const auto r = run(withBay(c.depth, c.width, c.boxes), start, seed);
      ++runs;
      Pose2D exit;
      const double detour = detourLength(start, c, np.avoidance.avoidance.d0, &exit);
      const auto free = run(hall(), exit, 1);
      ASSERT_TRUE(free.reached) << describe(free);
      const double bound = 2 * (detour / np.avoidance.avoidance.v + free.time);
      SCOPED_TRACE(testing::Message() << (c.boxes ? "bay" : "U") << " " << c.depth << " deep, " << c.width
                                      << " wide, start " << start.x << "," << start.y << "," << start.theta << ", bound " << bound
                                      << " s:" << describe(r));
      EXPECT_TRUE(r.reached);
      EXPECT_FALSE(r.collided);
      EXPECT_GE(r.avoidances, 1);
      EXPECT_LE(r.max_episodes_one_obstacle, 2);
      EXPECT_LE(r.time, bound);
      one_episode += r.avoidances == 1;
      std::printf("%s %.1f deep %.1f wide: %s, %d episodes (%d of one obstacle), %.1f s (bound %.1f), path %.2f m\n",
                  c.boxes ? "bay" : "U", c.depth, c.width, r.reached ? "reached" : "NOT reached", r.avoidances,
                  r.max_episodes_one_obstacle, r.time, bound, r.path_length);
    }
  }
  // most runs need one
  EXPECT_GE(one_episode, runs / 2) << one_episode << " of " << runs << " runs with one episode";
}

TEST(ConcaveObstacle, AFunnelWhoseArmsLeaveNoPassageIsGoneRoundAsOne) {
  // a V of two boxes opening towards the robot, the goal behind its apex, where the arms
  // leave a gap narrower than the robot: the scan shows two obstacles more than
  // same_obstacle_gate apart, yet there is no way between them, so they are one obstacle
  // (their hull) and the robot goes round it. (It drove into the apex and stood
  // e-stopped there until "avoidance longer than 90 s".)
  const NavigatorParams np = harness::defaultNavigatorParams();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int runs = 0;
  for (const double gap : {0.2, 0.35, 0.5})         // m between the arms' inner corners at the apex
    for (const double half_angle : {30.0, 40.0}) {  // deg, each arm to the axis
      const double a = half_angle * M_PI / 180, len = 1.6;
      Scene s = hall();
      for (const int side : {1, -1}) {
        // the arm's inner face ends gap/2 off the axis at the apex (x = kBayBack)
        const Vec2 inner_tip(kBayBack, side * gap / 2);
        const Vec2 along(-std::cos(a), side * std::sin(a));  // from the apex towards the mouth
        const Vec2 outward(side * std::sin(a), side * std::cos(a));
        const Vec2 outward_n = Vec2(-along.y(), along.x()) * (Vec2(-along.y(), along.x()).dot(outward) > 0 ? 1 : -1);
        const Vec2 c = inner_tip + along * (len / 2) + outward_n * (kThickness / 2);
        s.box(c, len, kThickness, std::atan2(along.y(), along.x()));
      }
      const Pose2D start{0.2 * U(rng), 0.2 * U(rng), 5 * M_PI / 180 * U(rng)};
      const auto r = run(s, start, unsigned(300 + runs++));
      SCOPED_TRACE(testing::Message() << "gap " << gap << " m, arms at " << half_angle << " deg, start " << start.x << ","
                                      << start.y << "," << start.theta << ":" << describe(r));
      EXPECT_TRUE(r.reached);
      EXPECT_FALSE(r.collided);
      EXPECT_LE(r.max_episodes_one_obstacle, 2);
      EXPECT_LE(r.time, 200.0);
      std::printf("funnel gap %.2f m, %.0f deg: %s, %d episodes (%d of one obstacle), %.1f s, path %.2f m\n", gap,
                  half_angle, r.reached ? "reached" : "NOT reached", r.avoidances, r.max_episodes_one_obstacle, r.time,
                  r.path_length);
    }
}

TEST(ConcaveObstacle, AWallLeavingNoPassageAtOneEndIsGoneRoundByTheOther) {
  // a wall 3.5-4 m long across the thesis room at 45-60 deg, one end near the room's wall:
  // the heading chose that end, where the passage is too narrow for the envelope (a dead
  // end), and the robot stood e-stopped in the corner until "avoidance longer than 90 s"
  // (16 of these 36 on the code before; the emergency stop's turn flip-flopping as well)
  int n = 0, reversed = 0;
  for (const double len : {3.5, 3.75, 4.0})
    for (const double deg : {-45.0, -60.0, 45.0})
      for (const double cy : {-0.6, -0.4, -0.2, 0.0}) {
        Scene s = harness::thesisRoom();
        s.box({2.4, deg > 0 ? -cy : cy}, len, 0.3, deg * M_PI / 180);
        harness::HarnessParams hp;
        hp.laser.noise = 0.005;
        hp.laser.seed = unsigned(7 + n++);
        hp.detection_delay = 0.8;
        hp.max_time = 300;
        Navigator nav(harness::defaultNavigatorParams());
        harness::Harness h(s, harness::Poster{}, Pose2D{5.0, 0.0, 0.0}, nav.params().mount, 0.25, hp);
        const auto r = h.run(nav, Pose2D{0, 0, 0});
        SCOPED_TRACE(testing::Message() << "wall " << len << " m at " << deg << " deg, centre y " << (deg > 0 ? -cy : cy) << ":"
                                        << describe(r));
        EXPECT_TRUE(r.reached);
        EXPECT_FALSE(r.collided);
        EXPECT_LE(r.max_episodes_one_obstacle, 2);
        for (const auto& t : r.transitions) reversed += t.cause.find("the other way round") != std::string::npos;
      }
  EXPECT_GT(reversed, 0);  // the geometry does exercise the choice
}

TEST(ConcaveObstacle, AnAvoidanceStartingAgainGoesRoundTheSameSide) {
  // a long wall across the way; the avoidance ends (forced: the navigator's reset, as when
  // another behaviour takes over) and a new one begins on the same wall seconds later with
  // the robot heading the other way: it keeps the side the first chose
  SupervisorParams sp;
  AvoidanceSupervisor sup(sp);
  ObstacleModel wall;
  for (int i = 0; i <= 40; ++i) wall.points.emplace_back(1.0, -2.0 + 0.1 * i);
  wall.spline = vs_nav_obstacles::BSpline::interpolate(vs_nav_obstacles::Points{{1.0, -2.0}, {1.0, 2.0}});
  auto go = [](const Pose2D&, double) { return Command{0.3, 0.0}; };
  auto out = sup.update({wall}, Pose2D{0, 0, 0.2}, Command{0.3, 0.0}, go, true, 0.0);
  ASSERT_TRUE(out.started);
  const bool first = out.clockwise;
  EXPECT_FALSE(out.side_kept);
  EXPECT_EQ(out.obstacle_episodes, 1);
  sup.reset();
  // 5 s later, heading the other way: the way round is not chosen afresh
  for (int i = 0; i < 50; ++i) sup.update({}, Pose2D{-3, 0, 0}, Command{0.3, 0.0}, go, true, 0.0, 0.1);
  out = sup.update({wall}, Pose2D{0, 0, -0.2}, Command{0.3, 0.0}, go, true, 0.0, 0.1);
  ASSERT_TRUE(out.started);
  EXPECT_EQ(out.clockwise, first);
  EXPECT_TRUE(out.side_kept);
  EXPECT_EQ(out.obstacle_id, 0);
  EXPECT_EQ(out.obstacle_episodes, 2);
  EXPECT_EQ(sup.maxEpisodesOnOneObstacle(), 2);
  // long after (beyond side_memory), or another obstacle: chosen afresh
  sup.reset();
  for (int i = 0; i < int(10 * (sp.side_memory + 1)); ++i)
    sup.update({}, Pose2D{-3, 0, 0}, Command{0.3, 0.0}, go, true, 0.0, 0.1);
  out = sup.update({wall}, Pose2D{0, 0, first ? -0.2 : 0.2}, Command{0.3, 0.0}, go, true, 0.0, 0.1);
  ASSERT_TRUE(out.started);
  EXPECT_NE(out.clockwise, first);
  EXPECT_FALSE(out.side_kept);
  EXPECT_EQ(out.obstacle_episodes, 3);  // the same obstacle all the same
  ObstacleModel other = wall;
  for (auto& q : other.points) q.x() += 3.0;
  other.spline = vs_nav_obstacles::BSpline::interpolate(vs_nav_obstacles::Points{{4.0, -2.0}, {4.0, 2.0}});
  AvoidanceSupervisor fresh(sp);
  fresh.update({wall}, Pose2D{0, 0, 0.2}, Command{0.3, 0.0}, go, true, 0.0);
  fresh.reset();
  out = fresh.update({other}, Pose2D{3, 0, -0.2}, Command{0.3, 0.0}, go, true, 0.0, 0.1);
  ASSERT_TRUE(out.started);
  EXPECT_EQ(out.obstacle_id, 1);
  EXPECT_EQ(out.obstacle_episodes, 1);
  EXPECT_FALSE(out.side_kept);
}

TEST(ConcaveObstacle, TheEndWaitsUntilTheApproachLeavesThePassedObstacleBehind) {
  // the escape holds beside an obstacle 3.5 m long the goal lies behind; the goal-driven
  // motion turns back towards the goal's axis and meets it a metre on, 7 s ahead — beyond
  // twice the horizon, within end_horizon: the avoidance does not end (it did: then began
  // again a few seconds later)
  SupervisorParams sp;
  ObstacleModel wall;  // along x at y = 0.6, from x = -1 to 2.5
  for (int i = 0; i <= 35; ++i) wall.points.emplace_back(-1.0 + 0.1 * i, 0.6);
  wall.spline = vs_nav_obstacles::BSpline::interpolate(vs_nav_obstacles::Points{{-1.0, 0.6}, {2.5, 0.6}});
  // the approach: straight ahead for 7 s, then a turn left into the wall
  auto go = [](const Pose2D&, double t) { return t < 7.0 ? Command{0.15, 0.0} : Command{0.15, 0.8}; };
  for (const double end_horizon : {0.0, sp.end_horizon}) {
    SupervisorParams q = sp;
    q.end_horizon = end_horizon;
    AvoidanceSupervisor sup(q);
    // begin: heading at the wall
    auto out = sup.update({wall}, Pose2D{0, 0, 0.6}, Command{0.3, 0.0}, [](const Pose2D&, double) { return Command{0.3, 0.0}; },
                          true, 0.0);
    ASSERT_TRUE(out.started);
    // along it, the goal-driven command turning away (right): the escape holds
    out = sup.update({wall}, Pose2D{0.5, 0.1, 0.0}, Command{0.15, -0.2}, go, true, 0.0);
    out = sup.update({wall}, Pose2D{0.52, 0.1, 0.0}, Command{0.15, -0.2}, go, true, 0.0);
    SCOPED_TRACE(end_horizon);
    if (end_horizon > 0) {
      EXPECT_TRUE(out.active);
      EXPECT_TRUE(out.end_blocked);
    } else {
      EXPECT_FALSE(out.active);  // the old end: within 2 x horizon it is clear
    }
  }
}

TEST(ConcaveObstacle, FromInsideAUModelFreeStepsLeadOutThenRoundIt) {
  // the robot starts inside a U (1.6 deep, 2.4 wide) facing its back, the goal behind it:
  // no convex model gives a way round from in there; model-free steps take it out of the
  // opening, then the avoidance goes round and the goal is reached without contact
  const Scene s = withBay(1.6, 2.4, false);
  const double front = kBayBack - 1.6;
  for (const double y : {-0.3, 0.0, 0.4}) {
    const auto r = run(s, Pose2D{front + 0.9, y, 0.0}, 7);
    SCOPED_TRACE(testing::Message() << "start y " << y << ":" << describe(r));
    EXPECT_TRUE(r.reached);
    EXPECT_FALSE(r.collided);
    EXPECT_GT(r.model_free_cycles, 0);
    EXPECT_LE(r.max_episodes_one_obstacle, 2);
  }
}

TEST(ModelFree, TheStepHeadsForTheOpeningWithoutContact) {
  // inside a U opening towards -x, facing its back (+x): forward is blocked within the
  // horizon; the chosen sample turns, and every sample chosen along the way stays clear
  vs_nav_obstacles::Points u;
  for (int i = 0; i <= 24; ++i) u.emplace_back(1.0 + 0.05 * i, 0.6);
  for (int i = 0; i <= 24; ++i) u.emplace_back(2.2, 0.6 - 0.05 * i);
  for (int i = 0; i <= 24; ++i) u.emplace_back(2.2 - 0.05 * i, -0.6);
  const Vec2 opening(0.5, 0.0);
  ModelFreeParams p;
  Pose2D pose{1.7, 0.0, 0.0};
  double closest = 1e9;
  for (int k = 0; k < 200 && pose.x > 0.9; ++k) {
    const auto step = modelFreeStep(u, pose, opening, p);
    ASSERT_TRUE(step.found) << k;
    pose = vs_nav_obstacles::unicycleStep(pose, step.command.v, step.command.w, 0.1);
    for (const auto& q : u) closest = std::min(closest, (q - Vec2(pose.x, pose.y)).norm());
  }
  EXPECT_LT(pose.x, 0.9);          // out of the U
  EXPECT_GT(closest, p.clearance);  // never closer than robot radius + margin
  EXPECT_TRUE(validate(p).empty());
  ModelFreeParams bad;
  bad.horizon = 0;
  bad.w_samples = 1;
  EXPECT_FALSE(validate(bad).empty());
}
