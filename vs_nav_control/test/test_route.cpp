// A route (issue 21): the odometric leg's law, the route session's rules, the goal session's
// next reference, and whole routes in the kinematic harness — two rooms joined by a 0.9 m
// door, the second room's poster out of view from the first waypoint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "vs_nav_control/goal_session.h"
#include "vs_nav_control/harness.h"
#include "vs_nav_control/odometric_leg.h"
#include "vs_nav_control/passage.h"
#include "vs_nav_control/route_session.h"
#include "vs_nav_obstacles/pose2d.h"

using namespace vs_nav_control;
using vs_nav_obstacles::testing::Scene;

namespace {

RouteWaypoint waypoint(const std::string& name, WaypointMode mode = WaypointMode::kStop,
                       std::optional<Pose2D> from_previous = std::nullopt, double switch_distance = 0.0) {
  RouteWaypoint w;
  w.name = name;
  w.request.image_width = 640;
  w.request.image_height = 480;
  w.mode = mode;
  w.from_previous = from_previous;
  w.switch_distance = switch_distance;
  return w;
}

NavigatorOutput output(Behaviour b, std::optional<Pose2D> goal_pose = std::nullopt, std::string failure = "") {
  NavigatorOutput o;
  o.behaviour = b;
  o.goal_pose = goal_pose;
  o.failure = failure;
  return o;
}

}  // namespace

// ---- the leg's law -----------------------------------------------------------------------

TEST(OdometricLeg, TurnsTowardsItsEndAndDrivesOnlyFacingIt) {
  OdometricLegParams p;
  const Pose2D end{3.0, 0.0, 0.0};
  const Command ahead = legCommand(Pose2D{0, 0, 0}, end, p);
  EXPECT_NEAR(ahead.v, p.speed, 1e-12);
  EXPECT_NEAR(ahead.w, 0.0, 1e-12);
  const Command left = legCommand(Pose2D{0, -1, 0}, Pose2D{0, 1, 0}, p);  // the end 90° to the left
  EXPECT_NEAR(left.v, 0.0, 1e-9);
  EXPECT_NEAR(left.w, p.w_max, 1e-12);
  const Command behind = legCommand(Pose2D{0, 0, 0}, Pose2D{-2, 0.1, 0}, p);
  EXPECT_EQ(behind.v, 0.0);
  EXPECT_GT(behind.w, 0.0);
  const Command near = legCommand(Pose2D{2.6, 0, 0}, end, p);  // 0.4 m: half speed with slow_distance 0.8
  EXPECT_NEAR(near.v, p.speed * 0.5, 1e-9);
  const Command at = legCommand(end, end, p);
  EXPECT_EQ(at.v, 0.0);
  EXPECT_EQ(at.w, 0.0);
  EXPECT_NEAR(legAlignCommand(Pose2D{0, 0, 0}, Pose2D{0, 0, 0.1}, p).w, p.turn_gain * 0.1, 1e-12);
  EXPECT_EQ(legAlignCommand(Pose2D{0, 0, 0}, Pose2D{0, 0, 0.1}, p).v, 0.0);
}

TEST(OdometricLeg, ParametersAreChecked) {
  EXPECT_EQ(validate(OdometricLegParams{}), "");
  OdometricLegParams p;
  p.speed = 0;
  p.max_time = -1;
  const std::string e = validate(p);
  EXPECT_NE(e.find("leg/speed"), std::string::npos) << e;
  EXPECT_NE(e.find("leg/max_time"), std::string::npos) << e;
  NavigatorParams np = harness::defaultNavigatorParams();
  np.leg.position_tolerance = 0;
  EXPECT_NE(validate(np).find("leg/position_tolerance"), std::string::npos);
}

// ---- the route session -------------------------------------------------------------------

TEST(RouteSession, ABadRouteIsRefusedWholeNamingTheWaypointAndTheField) {
  EXPECT_EQ(validate(std::vector<RouteWaypoint>{}), "the route has no waypoint");
  std::vector<RouteWaypoint> r{waypoint("hall"), waypoint("door", WaypointMode::kPass, Pose2D{2, 0, 0}),
                               waypoint("lab", WaypointMode::kStop, Pose2D{3, 1, 0.5})};
  EXPECT_EQ(validate(r), "");
  r[1].request.region = {0, 0, 700, 0, 700, 400, 0, 400};  // outside its 640x480 image
  r[2].from_previous = Pose2D{NAN, 0, 0};
  r[0].switch_distance = 0.5;  // a stop waypoint
  const std::string e = validate(r);
  EXPECT_NE(e.find("waypoint 0 (hall): switch_distance is for pass waypoints only"), std::string::npos) << e;
  EXPECT_NE(e.find("waypoint 1 (door): "), std::string::npos) << e;
  EXPECT_NE(e.find("waypoint 2 (lab): from_previous must be 3 finite numbers"), std::string::npos) << e;
  EXPECT_EQ(check(r).first_bad, 0);
  r[0].switch_distance = 0;
  EXPECT_EQ(check(r).first_bad, 1);  // the action's result names it
  EXPECT_EQ(check(std::vector<RouteWaypoint>{}).first_bad, -1);
  EXPECT_THROW(RouteSession(r, RouteParams{}, 0.0), std::invalid_argument);
  std::vector<RouteWaypoint> ends_passing{waypoint("a"), waypoint("b", WaypointMode::kPass)};
  EXPECT_NE(validate(ends_passing).find("waypoint 1 (b): the last waypoint must be STOP"), std::string::npos);
  EXPECT_EQ(check(ends_passing).first_bad, 1);
  RouteParams rp;
  rp.switch_distance = 0;
  EXPECT_NE(validate(rp).find("route/switch_distance"), std::string::npos);
}

TEST(RouteSession, StopWaypointsHandOverWhenReachedPassOnesWithinTheirSwitchDistance) {
  RouteSession s({waypoint("a"), waypoint("b", WaypointMode::kPass, Pose2D{2, 0, 0}, 0.5),
                  waypoint("c", WaypointMode::kPass, Pose2D{2, 0, 0}), waypoint("d", WaypointMode::kStop, Pose2D{1, 0, 0})},
                 RouteParams{}, 10.0);
  EXPECT_EQ(s.afterCycle(11.0, output(Behaviour::kGoalDriven, Pose2D{0.1, 0, 0}), true), RouteSession::Step::kContinue);
  EXPECT_EQ(s.afterCycle(12.0, output(Behaviour::kGoalDriven), false), RouteSession::Step::kContinue);  // lost once
  EXPECT_EQ(s.afterCycle(20.0, output(Behaviour::kGoalReached, Pose2D{0.01, 0, 0.01}), true),
            RouteSession::Step::kHandOver);
  EXPECT_EQ(s.current(), 1u);
  // b: its own switch distance 0.5 m
  EXPECT_EQ(s.afterCycle(21.0, output(Behaviour::kGoalDriven, Pose2D{-0.55, 0, 0}), true), RouteSession::Step::kContinue);
  EXPECT_EQ(s.afterCycle(22.0, output(Behaviour::kGoalDriven, Pose2D{-0.45, 0, 0}), true), RouteSession::Step::kHandOver);
  // c: the default 0.6 m; a search on the way
  NavigatorOutput search = output(Behaviour::kSearch);
  search.transition = Transition{23.0, Behaviour::kObjectRecognition, Behaviour::kSearch, "not recognised"};
  EXPECT_EQ(s.afterCycle(23.0, search, false), RouteSession::Step::kContinue);
  EXPECT_EQ(s.afterCycle(25.0, output(Behaviour::kGoalDriven, Pose2D{-0.59, 0.0, 0}), true), RouteSession::Step::kHandOver);
  EXPECT_EQ(s.afterCycle(30.0, output(Behaviour::kGoalReached, Pose2D{0.02, 0, 0}), true), RouteSession::Step::kReached);
  ASSERT_EQ(s.records().size(), 4u);
  EXPECT_DOUBLE_EQ(s.records()[0].reached_at, 10.0);
  EXPECT_DOUBLE_EQ(s.records()[0].leg_duration, 10.0);
  EXPECT_EQ(s.records()[0].losses, 1);
  EXPECT_DOUBLE_EQ(s.records()[1].leg_duration, 2.0);
  EXPECT_EQ(s.records()[2].searches, 1);
  EXPECT_DOUBLE_EQ(s.records()[3].reached_at, 20.0);
  EXPECT_NEAR(s.lastStopError().distance, 0.02, 1e-12);
}

TEST(RouteSession, APassWaypointMayHandOverByItsPostersImageSize) {
  RouteWaypoint b = waypoint("b", WaypointMode::kPass, Pose2D{2, 0, 0}, 0.3);
  b.switch_ratio = 0.8;
  RouteSession s({b, waypoint("c", WaypointMode::kStop, Pose2D{1, 0, 0})}, RouteParams{}, 0.0);
  NavigatorOutput o = output(Behaviour::kGoalDriven);  // no pose estimate: the image alone
  o.image_scale = 0.75;
  EXPECT_EQ(s.afterCycle(1.0, o, true), RouteSession::Step::kContinue);
  o.image_scale = 0.85;
  EXPECT_EQ(s.afterCycle(2.0, o, false), RouteSession::Step::kContinue) << "not tracked: no hand-over";
  EXPECT_EQ(s.afterCycle(3.0, o, true), RouteSession::Step::kHandOver);
  RouteWaypoint bad = waypoint("x");
  bad.switch_ratio = 0.8;  // a stop waypoint
  EXPECT_NE(validate(std::vector<RouteWaypoint>{bad}).find("switch_ratio is for pass waypoints only"), std::string::npos);
  RouteWaypoint nan = waypoint("y", WaypointMode::kPass);
  nan.switch_ratio = NAN;
  EXPECT_NE(validate(std::vector<RouteWaypoint>{nan, waypoint("z")}).find("switch_ratio must be in [0, 2]"),
            std::string::npos);
}

TEST(RouteSession, AFailedWaypointEndsTheRouteNamingIt) {
  RouteSession s({waypoint("a"), waypoint("lab", WaypointMode::kStop, Pose2D{2, 0, 0})}, RouteParams{}, 0.0);
  EXPECT_EQ(s.afterCycle(1.0, output(Behaviour::kGoalReached, Pose2D{}), true), RouteSession::Step::kHandOver);
  EXPECT_EQ(s.afterCycle(2.0, output(Behaviour::kFailed, std::nullopt, "poster not found after turning 361 deg"), false),
            RouteSession::Step::kFailed);
  EXPECT_EQ(s.failure(), "waypoint 1 (lab): poster not found after turning 361 deg");
  EXPECT_EQ(s.records().size(), 1u);
}

// ---- the goal session's next reference ----------------------------------------------------

TEST(GoalSessionRoute, TheNextReferenceKeepsTheGoalActiveUntilTheDetectorRefusesOrIsSilent) {
  GoalSession g(5.0);
  const auto id1 = g.begin(0.0);
  g.onReferenceStatus(id1, true, "", 0.5);
  ASSERT_TRUE(g.active());
  const auto id2 = g.nextReference(10.0);
  EXPECT_EQ(id2, id1 + 1);
  EXPECT_TRUE(g.active());  // the navigator drives on
  EXPECT_TRUE(g.awaitingReference());
  g.onReferenceStatus(id1, false, "late answer for the old one", 10.2);  // ignored
  EXPECT_TRUE(g.active());
  g.onReferenceStatus(id2, true, "", 10.3);
  EXPECT_FALSE(g.awaitingReference());
  EXPECT_FALSE(g.cycle(11.0, Behaviour::kOdometricLeg).ended);

  const auto id3 = g.nextReference(20.0);
  g.onReferenceStatus(id3, false, "no features in the region", 20.5);
  auto c = g.cycle(20.6);
  ASSERT_TRUE(c.ended);
  EXPECT_EQ(c.ended->outcome, GoalOutcome::kFailed);
  EXPECT_NE(c.ended->reason.find("no features in the region"), std::string::npos);
  EXPECT_TRUE(c.publish_stop);

  GoalSession silent(5.0);
  silent.onReferenceStatus(silent.begin(0.0), true, "", 0.1);
  silent.nextReference(1.0);
  EXPECT_FALSE(silent.cycle(5.9).ended);
  c = silent.cycle(6.1);
  ASSERT_TRUE(c.ended);
  EXPECT_NE(c.ended->reason.find("did not answer on the next waypoint's reference"), std::string::npos);
}

// ---- whole routes in the harness ------------------------------------------------------------

namespace {

/// Two rooms, x in [-1.5, 4] and [4, 10], y in [-2, 2], joined by a 0.9 m door in the
/// partition at x = 4, centred on y = door_y.
Scene twoRooms(double door_y = -1.0) {
  Scene s;
  s.polyline({{-1.5, -2.0}, {10.0, -2.0}, {10.0, 2.0}, {-1.5, 2.0}, {-1.5, -2.0}});
  s.polyline({{4.0, 2.0}, {4.0, door_y + 0.45}});
  s.polyline({{4.0, door_y - 0.45}, {4.0, -2.0}});
  return s;
}

struct TwoRoomRoute {
  std::vector<harness::RouteStopTruth> truth;
  std::vector<RouteWaypoint> route;
};

/// Waypoint 0 faces a poster on the first room's side wall; waypoint 1 a poster on the
/// second room's far wall: from waypoint 0 it is behind the robot and behind the partition.
TwoRoomRoute twoRoomRoute(WaypointMode first_mode = WaypointMode::kStop, double far_y = -0.8) {
  TwoRoomRoute r;
  harness::Poster p0;
  p0.center = Vec3(1.5, 2.0, 0.9);
  p0.yaw = -M_PI / 2;
  harness::Poster p1;
  p1.center = Vec3(10.0, far_y, 0.9);
  p1.yaw = M_PI;
  const Pose2D g0{1.5, 0.0, M_PI / 2}, g1{8.0, far_y, 0.0};
  r.truth = {{p0, g0}, {p1, g1}};
  r.route = {waypoint("side wall", first_mode), waypoint("far room", WaypointMode::kStop, vs_nav_obstacles::between(g0, g1))};
  return r;
}

harness::HarnessParams routeHarnessParams() {
  harness::HarnessParams hp;
  hp.occlusion = true;
  hp.max_time = 400.0;
  hp.laser.noise = 0.005;
  if (std::getenv("VS_NAV_TRACE")) hp.keep_trace = true;
  return hp;
}

std::string describe(const harness::RouteRunResult& rr) {
  std::string s = "reached " + std::to_string(rr.reached) + ", failure '" + rr.failure + "'";
  for (std::size_t k = 0; k < rr.transitions.size(); ++k)
    for (const auto& t : rr.transitions[k])
      s += "\n  wp" + std::to_string(k) + " " + std::to_string(t.stamp) + " " + toString(t.from) + " -> " + toString(t.to) +
           ": " + t.cause;
  return s;
}

}  // namespace

TEST(RouteHarness, TwoRoomsThroughADoorTheSecondPosterFoundOnTheOdometricLeg) {
  const auto np = harness::defaultNavigatorParams();
  TwoRoomRoute tr = twoRoomRoute();
  harness::Harness h(twoRooms(), tr.truth[0].poster, tr.truth[0].goal, np.mount, np.safety.robot_radius,
                     routeHarnessParams());
  ASSERT_TRUE(h.inView(tr.truth[0].goal)) << "waypoint 0 sees its poster";
  h.setTarget(tr.truth[1].poster, tr.truth[1].goal);
  for (double th = -M_PI; th < M_PI; th += 0.2) EXPECT_FALSE(h.inView(Pose2D{1.5, 0.0, th})) << "seen from waypoint 0 at " << th;
  const auto rr = harness::runRoute(h, tr.truth, tr.route, RouteParams{}, np, Pose2D{0.0, -0.5, 1.0});
  harness::printTrace(rr.run, "", 10);
  SCOPED_TRACE(describe(rr));
  EXPECT_TRUE(rr.completed);
  EXPECT_FALSE(rr.run.collided);
  ASSERT_EQ(rr.position_errors.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_LT(rr.position_errors[k], 0.05) << "waypoint " << k;
    EXPECT_LT(rr.heading_errors[k], 2 * M_PI / 180) << "waypoint " << k;
  }
  // the second waypoint began on the leg and its poster was detected on the way
  ASSERT_EQ(rr.transitions.size(), 2u);
  ASSERT_FALSE(rr.transitions[1].empty());
  EXPECT_EQ(rr.transitions[1].front().from, Behaviour::kOdometricLeg);
}

TEST(RouteHarness, DoorsAnywhereInThePartitionArePassed) {
  // the door on the straight way, above it and below it; the far poster on either side
  const auto np = harness::defaultNavigatorParams();
  for (const double door_y : {-1.2, -0.3, 0.6, 1.3})
    for (const double far_y : {-0.8, 0.9}) {
      TwoRoomRoute tr = twoRoomRoute(WaypointMode::kStop, far_y);
      harness::Harness h(twoRooms(door_y), tr.truth[0].poster, tr.truth[0].goal, np.mount, np.safety.robot_radius,
                         routeHarnessParams());
      const auto rr = harness::runRoute(h, tr.truth, tr.route, RouteParams{}, np, Pose2D{0.0, -0.5, 1.0});
      SCOPED_TRACE("door at y " + std::to_string(door_y) + ", far poster at y " + std::to_string(far_y) + ": " +
                   describe(rr));
      EXPECT_TRUE(rr.completed);
      EXPECT_FALSE(rr.run.collided);
      if (rr.position_errors.size() == 2) {
        EXPECT_LT(rr.position_errors[1], 0.05);
      }
    }
}

TEST(RouteHarness, APassWaypointIsLeftWithoutStopping) {
  const auto np = harness::defaultNavigatorParams();
  TwoRoomRoute tr = twoRoomRoute(WaypointMode::kPass);
  tr.route[0].switch_distance = 0.8;
  harness::HarnessParams hp = routeHarnessParams();
  hp.keep_trace = true;
  harness::Harness h(twoRooms(), tr.truth[0].poster, tr.truth[0].goal, np.mount, np.safety.robot_radius, hp);
  const auto rr = harness::runRoute(h, tr.truth, tr.route, RouteParams{}, np, Pose2D{0.0, -1.2, 1.2});
  SCOPED_TRACE(describe(rr));
  ASSERT_TRUE(rr.completed);
  EXPECT_FALSE(rr.run.collided);
  ASSERT_EQ(rr.position_errors.size(), 2u);
  EXPECT_LT(rr.position_errors[0], 0.8 + 0.05) << "handed over within its switch distance (by the truth)";
  EXPECT_GT(rr.position_errors[0], 0.3) << "not driven to the waypoint";
  EXPECT_LT(rr.position_errors[1], 0.05);
  // the robot did not stand still at the hand-over
  const auto& tr0 = rr.transitions[1];
  ASSERT_FALSE(tr0.empty());
  const double handover = tr0.front().stamp;
  double slowest = 1e9;
  for (const auto& q : rr.run.trace)
    if (q.t > handover - 3.0 && q.t < handover + 1.0) slowest = std::min(slowest, std::abs(q.cmd.v) + std::abs(q.cmd.w));
  EXPECT_GT(slowest, 0.02);
}

TEST(RouteHarness, APassWaypointIsLeftWhenItsPosterLooksLargeEnough) {
  // switch_ratio 0.8 and a switch distance too small to matter: the hand-over comes where
  // the poster looks 0.8 times its reference's size, farther from it than the waypoint (its
  // poster 2 m away; the robot coming from the side, it looks smaller there than head-on),
  // by the image alone; the start is 1.9 m from the waypoint
  const auto np = harness::defaultNavigatorParams();
  TwoRoomRoute tr = twoRoomRoute(WaypointMode::kPass);
  tr.route[0].switch_distance = 0.01;
  tr.route[0].switch_ratio = 0.8;
  harness::Harness h(twoRooms(), tr.truth[0].poster, tr.truth[0].goal, np.mount, np.safety.robot_radius,
                     routeHarnessParams());
  const auto rr = harness::runRoute(h, tr.truth, tr.route, RouteParams{}, np, Pose2D{0.0, -1.2, 1.2});
  SCOPED_TRACE(describe(rr));
  ASSERT_TRUE(rr.completed);
  EXPECT_FALSE(rr.run.collided);
  ASSERT_EQ(rr.position_errors.size(), 2u);
  EXPECT_GT(rr.position_errors[0], 0.25) << "handed over by the image's size, before the switch distance";
  EXPECT_LT(rr.position_errors[0], 1.6);
  EXPECT_LT(rr.position_errors[1], 0.05);
}

TEST(RouteHarness, AWaypointWhosePosterCannotBeFoundFailsTheRouteNamingIt) {
  // the taught pose of the second waypoint is wrong: in the first room, facing its corner,
  // from where the far poster cannot be seen whatever the heading: the leg ends, the search
  // turns a whole turn, the route fails on that waypoint
  const auto np = harness::defaultNavigatorParams();
  TwoRoomRoute tr = twoRoomRoute();
  tr.route[1].from_previous = vs_nav_obstacles::between(tr.truth[0].goal, Pose2D{2.8, 1.2, M_PI / 4});
  harness::Harness h(twoRooms(), tr.truth[0].poster, tr.truth[0].goal, np.mount, np.safety.robot_radius,
                     routeHarnessParams());
  const auto rr = harness::runRoute(h, tr.truth, tr.route, RouteParams{}, np, Pose2D{0.0, -0.5, 1.0});
  SCOPED_TRACE(describe(rr));
  EXPECT_FALSE(rr.completed);
  EXPECT_FALSE(rr.run.collided);
  EXPECT_EQ(rr.reached, 1u);
  EXPECT_NE(rr.failure.find("waypoint 1 (far room): poster not found after turning"), std::string::npos) << rr.failure;
  ASSERT_EQ(rr.transitions.size(), 2u);
  std::vector<Behaviour> seq;
  for (const auto& t : rr.transitions[1]) seq.push_back(t.to);
  EXPECT_NE(std::find(seq.begin(), seq.end(), Behaviour::kObjectRecognition), seq.end()) << "the leg ended, looking";
  EXPECT_NE(std::find(seq.begin(), seq.end(), Behaviour::kSearch), seq.end());
}

// ---- passages -------------------------------------------------------------------------------

namespace {

/// A wall across x = 2 with a gap of `width` centred on y = `centre`, sampled every 2 cm.
vs_nav_obstacles::Points wallWithGap(double width, double centre = 0.0) {
  vs_nav_obstacles::Points pts;
  for (double y = -3.0; y <= 3.0; y += 0.02)
    if (std::abs(y - centre) > width / 2) pts.emplace_back(2.0, y);
  return pts;
}

}  // namespace

TEST(Passage, ADoorOnTheWayIsFoundBetweenItsEdges) {
  const PassageParams p;
  const auto s = findPassage(wallWithGap(0.9, 0.2), Vec2(0, 0), Vec2(5, 0.4), p);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->width(), 0.9, 0.05);
  EXPECT_NEAR(s->centre().x(), 2.0, 1e-9);
  EXPECT_NEAR(s->centre().y(), 0.2, 0.03);
  EXPECT_NEAR(s->normal.x(), 1.0, 1e-6) << "pointing the way the robot crosses it";
  // wide enough for the envelope avoidance: not a passage; too narrow: no way through
  EXPECT_FALSE(findPassage(wallWithGap(1.3), Vec2(0, 0), Vec2(5, 0), p));
  EXPECT_FALSE(findPassage(wallWithGap(0.5), Vec2(0, 0), Vec2(5, 0), p));
  // beyond the look-ahead, or behind the robot
  EXPECT_FALSE(findPassage(wallWithGap(0.9), Vec2(-2, 0), Vec2(5, 0), p));
  EXPECT_FALSE(findPassage(wallWithGap(0.9), Vec2(3, 0), Vec2(6, 0), p));
  // one obstacle beside the way is no passage
  vs_nav_obstacles::Points one;
  for (double x = 0.5; x < 3; x += 0.02) one.emplace_back(x, 0.4);
  EXPECT_FALSE(findPassage(one, Vec2(0, 0), Vec2(5, 0), p));
  PassageParams off = p;
  off.enabled = false;
  EXPECT_FALSE(findPassage(wallWithGap(0.9), Vec2(0, 0), Vec2(5, 0), off));
}

TEST(Passage, ItsCentreLineIsFollowedThroughAndThenLeft) {
  const PassageParams p;
  const auto s = findPassage(wallWithGap(0.9, 0.2), Vec2(0, 0), Vec2(5, 0.2), p);
  ASSERT_TRUE(s);
  Pose2D q{0.0, -0.3, 0.3};  // off the line, heading across it
  double worst = 0.0;
  for (int k = 0; k < 400 && !passed(q, *s, p); ++k) {
    const Command c = passageCommand(q, *s, p);
    q = vs_nav_obstacles::unicycleStep(q, c.v, c.w, 0.05);
    if (std::abs(q.x - 2.0) < 0.3) worst = std::max(worst, std::abs(q.y - 0.2));
  }
  EXPECT_TRUE(passed(q, *s, p));
  EXPECT_LT(worst, 0.1) << "within 10 cm of the door's centre while in it";
}

TEST(RouteHarness, ADoorOnTheStraightWayIsPassedOnItsCentreLineWithoutAvoidance) {
  // waypoint 0 -> waypoint 1 crosses the partition at y = -0.31: a door there
  const auto np = harness::defaultNavigatorParams();
  TwoRoomRoute tr = twoRoomRoute();
  harness::HarnessParams hp = routeHarnessParams();
  hp.keep_trace = true;
  harness::Harness h(twoRooms(-0.3), tr.truth[0].poster, tr.truth[0].goal, np.mount, np.safety.robot_radius, hp);
  const auto rr = harness::runRoute(h, tr.truth, tr.route, RouteParams{}, np, Pose2D{0.0, -0.5, 1.0});
  SCOPED_TRACE(describe(rr));
  ASSERT_TRUE(rr.completed);
  EXPECT_FALSE(rr.run.collided);
  int passage_cycles = 0;
  double in_door = 0.0;
  for (const auto& q : rr.run.trace) {
    if (q.controller.rfind("passage", 0) == 0) ++passage_cycles;
    if (std::abs(q.pose.x - 4.0) < 0.25) in_door = std::max(in_door, std::abs(q.pose.y + 0.3));
  }
  EXPECT_GT(passage_cycles, 10);
  EXPECT_LT(in_door, 0.15) << "the door's centre within 15 cm (its edges 45 cm away)";
  for (const auto& t : rr.transitions[1]) EXPECT_NE(t.to, Behaviour::kCollisionAvoidance) << t.cause;
}

TEST(RouteHarness, TheShippedThreeRoomsFirstDoorWithThickWallsIsPassedOnItsCentreLine) {
  // three_rooms.yaml's rooms A and B (walls 0.1 m thick, the cylinder 0.8 m beside the door's
  // axis), its first two waypoints and start
  const auto np = harness::defaultNavigatorParams();
  Scene s;
  auto wall = [&](Vec2 a, Vec2 b) {
    const Vec2 c = (a + b) / 2, d = b - a;
    s.box(c, d.norm(), 0.1, std::atan2(d.y(), d.x()));
  };
  wall({0, 0}, {10, 0});
  wall({10, 0}, {10, 4.5});
  wall({0, 4.5}, {10, 4.5});
  wall({0, 0}, {0, 4.5});
  wall({5, 0}, {5, 1.8});
  wall({5, 2.7}, {5, 4.5});
  s.circles.push_back({Vec2(5.85, 1.45), 0.2});
  s.box({1.4, 0.8}, 0.6, 0.5, 0.5);
  harness::Poster p0, p1;
  p0.center = Vec3(0.056, 2.25, 1.0);
  p0.yaw = 0;
  p0.width = p0.height = 0.8;
  p1.center = Vec3(9.944, 2.25, 1.0);
  p1.yaw = M_PI;
  p1.width = p1.height = 0.8;
  const Pose2D g0{2.0, 2.25, M_PI}, g1{8.0, 2.25, 0.0};
  std::vector<harness::RouteStopTruth> truth{{p0, g0}, {p1, g1}};
  std::vector<RouteWaypoint> route{waypoint("a"), waypoint("b", WaypointMode::kStop, vs_nav_obstacles::between(g0, g1))};
  harness::HarnessParams hp = routeHarnessParams();
  hp.keep_trace = true;
  harness::Harness h(s, p0, g0, np.mount, np.safety.robot_radius, hp);
  const auto rr = harness::runRoute(h, truth, route, RouteParams{}, np, Pose2D{3.6, 1.3, 160 * M_PI / 180});
  SCOPED_TRACE(describe(rr));
  EXPECT_TRUE(rr.completed);
  EXPECT_FALSE(rr.run.collided);
  ASSERT_EQ(rr.position_errors.size(), 2u);
  EXPECT_LT(rr.position_errors[1], 0.05);
  double in_door = 0.0;
  int passage_cycles = 0;
  for (const auto& q : rr.run.trace) {
    if (q.controller.rfind("passage", 0) == 0) ++passage_cycles;
    if (std::abs(q.pose.x - 5.0) < 0.3) in_door = std::max(in_door, std::abs(q.pose.y - 2.25));
  }
  EXPECT_GT(passage_cycles, 10);
  EXPECT_LT(in_door, 0.1);
  for (const auto& t : rr.transitions[1]) EXPECT_NE(t.to, Behaviour::kCollisionAvoidance) << t.cause;
}

TEST(RouteHarness, APosterNeverTrackedIsNotPlacedFromTheTrackersEstimate) {
  // on the leg, the tracker reports the next poster ESTIMATED (a detection it did not go on
  // tracking), with corners and a plane: the navigator neither places the goal from it nor
  // starts positioning towards it; it stays on the leg
  const auto np = harness::defaultNavigatorParams();
  Navigator nav(np);
  nav.startLeg(Pose2D{3.0, 0.0, 0.0});
  NavigatorOutput out;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    nav.onOdometry(OdometrySample{t, Pose2D{}, 0.0, 0.0});
    nav.onObstacles(ObstacleObservation{t, {}});
    TargetObservation e;
    e.stamp = t;
    e.status = TargetState::kEstimated;
    e.corners = {Vec2(-0.1, -0.1), Vec2(0.1, -0.1), Vec2(0.1, 0.1), Vec2(-0.1, 0.1)};
    e.plane = Plane{Vec3(0, 0, 1), 1.5};
    nav.onTarget(e);
    out = nav.update(t);
  }
  EXPECT_EQ(out.behaviour, Behaviour::kOdometricLeg);
  EXPECT_FALSE(out.goal_pose) << "placed from an estimate of a poster never tracked";
  EXPECT_EQ(out.controller, "odometric leg");
  EXPECT_GT(out.command.v, 0.0);
}
