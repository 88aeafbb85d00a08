// The navigator in the closed-loop kinematic harness (ideal corner projections, analytic
// obstacles through the obstacle core) and with hand-fed inputs (stale, bad).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>

#include "vs_nav_control/harness.h"
#include "vs_nav_control/navigator.h"
#include "vs_nav_obstacles/pose2d.h"

using namespace vs_nav_control;
using vs_nav_obstacles::testing::Scene;

namespace {

const Pose2D kGoal{5.0, 0.0, 0.0};

Scene room() { return harness::thesisRoom(); }

harness::RunResult runFrom(const Scene& scene, const Pose2D& start, NavigatorParams np = harness::defaultNavigatorParams(),
                           harness::HarnessParams hp = harness::HarnessParams{}) {
  Navigator nav(np);
  if (std::getenv("VS_NAV_TRACE")) hp.keep_trace = true;  // prints the run, for debugging
  harness::Harness h(scene, harness::Poster{}, kGoal, np.mount, np.safety.robot_radius, hp);
  auto r = h.run(nav, start);
  harness::printTrace(r, "", 5);
  return r;
}

std::vector<Behaviour> behaviours(const harness::RunResult& r) {
  std::vector<Behaviour> b;
  for (const auto& t : r.transitions) b.push_back(t.to);
  return b;
}

std::string describe(const harness::RunResult& r) {
  std::ostringstream os;
  for (const auto& t : r.transitions) os << " [" << t.stamp << " " << toString(t.to) << ": " << t.cause << "]";
  os << " final err " << r.position_error << " m " << r.heading_error * 180 / M_PI << " deg, t " << r.time;
  return os.str();
}

}  // namespace

TEST(VisualPositioning, TheGoalPoseIsFromWhereTheImageWasTaken) {
  // the robot turning at 0.4 rad/s near the goal, every image reaching the navigator 0.3 s
  // after it was taken: the goal pose is the robot's now (the image placed from the pose at
  // its stamp, odometry carrying it on), not 0.12 rad behind
  const NavigatorParams np = harness::defaultNavigatorParams();
  Navigator nav(np);
  harness::Harness h(room(), harness::Poster{}, kGoal, np.mount, np.safety.robot_radius, {});
  const double w = 0.4, lag = 0.3, dt = 0.05;
  const auto poseAt = [&](double t) { return Pose2D{3.5, 0.1, -0.15 + w * t}; };
  double worst_heading = 0, worst_position = 0;
  for (double t = 0; t < 0.75; t += dt) {
    nav.onOdometry(OdometrySample{t, poseAt(t), 0.0, w});
    nav.onObstacles(h.sense(poseAt(t), t));
    const double seen = std::max(0.0, t - lag);
    nav.onTarget(h.observe(poseAt(seen), seen, true, seen));
    const NavigatorOutput out = nav.update(t);
    if (t < lag || !out.goal_pose) continue;
    const Pose2D truth = vs_nav_obstacles::between(kGoal, poseAt(t));
    worst_heading = std::max(worst_heading, std::abs(wrapAngle(out.goal_pose->theta - truth.theta)));
    worst_position = std::max(worst_position, std::hypot(out.goal_pose->x - truth.x, out.goal_pose->y - truth.y));
  }
  EXPECT_LT(worst_heading, 0.01);
  EXPECT_LT(worst_position, 0.01);
  std::printf("0.3 s late images, turning 0.4 rad/s: goal pose within %.4f rad, %.4f m of the truth\n", worst_heading,
              worst_position);
}

TEST(VisualPositioning, LateImagesStillReachTheGoal) {
  // every target reaches the navigator 0.3 s after its image (a loaded machine): reached as
  // without latency, only an image taken after the stop confirming
  harness::HarnessParams hp;
  hp.image_latency = 0.3;
  for (const Pose2D& start : {Pose2D{2.5, 0.0, 0.0}, Pose2D{2.5, 0.6, -0.15}, Pose2D{3.5, -0.8, 0.2}}) {
    const auto r = runFrom(room(), start, harness::defaultNavigatorParams(), hp);
    SCOPED_TRACE(testing::Message() << "start " << start.x << " " << start.y << " " << start.theta << describe(r));
    EXPECT_TRUE(r.reached);
    EXPECT_LE(r.position_error, 0.02);
    EXPECT_LE(r.heading_error, M_PI / 180);
    std::printf("latency %.1f s, start (%.1f, %.1f, %.2f): %.1f cm, %.2f deg\n", hp.image_latency, start.x, start.y,
                start.theta, 100 * r.position_error, r.heading_error * 180 / M_PI);
  }
}

TEST(VisualPositioning, GridOfStartPosesReachesTheGoal) {
  // the poster in view at the start; IBVS (IJP) then the axis positioning: within 2 cm and
  // 1°, and the poster never leaves the view (there is no obstacle to make it)
  for (double x : {1.0, 2.5, 3.5})
    for (double y : {-0.8, 0.0, 0.6})
      for (double th : {-0.15, 0.0, 0.2}) {
        const Pose2D start{x, y, th};
        harness::Harness probe(room(), harness::Poster{}, kGoal, CameraMount{0, 0, 0.9}, 0.25, {});
        if (!probe.inView(start)) continue;
        const auto r = runFrom(room(), start);
        SCOPED_TRACE(testing::Message() << "start " << x << " " << y << " " << th << describe(r));
        EXPECT_TRUE(r.reached);
        EXPECT_LE(r.position_error, 0.02);
        EXPECT_LE(r.heading_error, M_PI / 180);
        EXPECT_EQ(r.view_losses, 0);
        EXPECT_FALSE(r.collided);
      }
}

TEST(VisualPositioning, EveryGoalLawReachesTheGoal) {
  for (auto law : {GoalLaw::kIJP, GoalLaw::kIJPU, GoalLaw::kIJC, GoalLaw::kIJCU, GoalLaw::kPBVS, GoalLaw::kHVS})
    for (const Pose2D& start : {Pose2D{1.0, 0.5, -0.1}, Pose2D{2.0, -0.6, 0.15}}) {
      auto np = harness::defaultNavigatorParams();
      np.servo.law = law;
      const auto r = runFrom(room(), start, np);
      SCOPED_TRACE(testing::Message() << toString(law) << " from " << start.x << " " << start.y << describe(r));
      EXPECT_TRUE(r.reached);
      EXPECT_EQ(r.view_losses, 0);
    }
}

TEST(VisualPositioning, FourStepSchemeReachesTheGoalWithEstimation) {
  // the four-step turns take the poster out of a perspective view; the (ideal) estimate
  // carries the navigator through
  auto np = harness::defaultNavigatorParams();
  np.positioning = PositioningScheme::kFourStep;
  np.positioning_distance = 1.0;
  np.estimation_grace = 60.0;
  const auto r = runFrom(room(), Pose2D{2.0, 0.4, 0.0}, np);
  SCOPED_TRACE(describe(r));
  EXPECT_TRUE(r.reached);
}

TEST(VisualPositioning, TheManoeuvreWaitsUntilItsRollOutIsClear) {
  // a box between the robot and the goal's axis, 1.8 m before the goal: the four steps'
  // sideways leg would run into it (an avoidance, then the four steps again from the same
  // place: the loop of the spherical scheme's failures in the harness benchmark). IBVS goes
  // on past the box, the manoeuvre begins once its roll-out is clear, no avoidance at all
  for (auto scheme : {PositioningScheme::kFourStep, PositioningScheme::kSpherical}) {
    auto np = harness::defaultNavigatorParams();
    np.positioning = scheme;
    np.estimation_grace = 60.0;
    Scene s = room();
    s.box({3.2, -0.05}, 0.3, 0.2);
    harness::HarnessParams hp;
    hp.keep_trace = true;
    const auto r = runFrom(s, Pose2D{3.2, 0.45, 0.0}, np, hp);
    SCOPED_TRACE(testing::Message() << toString(scheme) << describe(r));
    EXPECT_TRUE(r.reached);
    EXPECT_FALSE(r.collided);
    EXPECT_EQ(r.avoidances, 0);
    bool waited = false;
    for (const auto& q : r.trace) waited |= q.controller.find("positioning not clear") != std::string::npos;
    EXPECT_TRUE(waited);
  }
}

namespace {

std::size_t findFrom(const std::vector<Behaviour>& b, Behaviour x, std::size_t from) {
  for (std::size_t i = from; i < b.size(); ++i)
    if (b[i] == x) return i;
  return b.size();
}

}  // namespace

TEST(BehaviourChain, AnObstacleHidesThePosterAndTheRobotStillArrives) {
  // a wall across the way, at 45°: going along it takes the poster out of view and the
  // avoidance ends with it still out of view; estimation, re-acquisition and re-detection
  // bring the robot to the goal. 3 m long: round a 2.5 m wall the avoidance now lasts until
  // the poster is back in view (it ends only once the approach is clear of the wall)
  Scene s = room();
  s.box({2.4, -0.4}, 3.0, 0.3, -M_PI / 4);
  harness::HarnessParams hp;
  hp.laser.noise = 0.005;
  hp.detection_delay = 0.8;
  const auto np = harness::defaultNavigatorParams();
  const auto r = runFrom(s, Pose2D{0.0, 0.0, 0.0}, np, hp);
  SCOPED_TRACE(describe(r));
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.collided);
  EXPECT_GE(r.view_losses, 1);
  EXPECT_GE(r.min_center_distance, np.avoidance.avoidance.d0 - 0.07);  // sharp box corners: the spline rounds them
  const auto b = behaviours(r);
  const auto i1 = findFrom(b, Behaviour::kGoalDriven, 0);
  const auto i2 = findFrom(b, Behaviour::kCollisionAvoidance, i1);
  const auto i3 = findFrom(b, Behaviour::kTargetReacquisition, i2);
  const auto i4 = findFrom(b, Behaviour::kObjectRecognition, i3);
  const auto i5 = findFrom(b, Behaviour::kGoalDriven, i4);
  const auto i6 = findFrom(b, Behaviour::kGoalReached, i5);
  EXPECT_LT(i6, b.size()) << "expected GOAL_DRIVEN, COLLISION_AVOIDANCE, TARGET_REACQUISITION, OBJECT_RECOGNITION, "
                             "GOAL_DRIVEN, GOAL_REACHED in this order";
}

TEST(BehaviourChain, TheThesisExperimentsBox) {
  // §3.5.6: the box between the start and the goal; the poster leaves the view while the
  // robot goes round it and is re-detected when it comes back
  Scene s = room();
  s.box({2.6, 0.05}, 0.5, 0.6);
  harness::HarnessParams hp;
  hp.laser.noise = 0.005;
  const auto np = harness::defaultNavigatorParams();
  const auto r = runFrom(s, Pose2D{0.0, 0.0, 0.0}, np, hp);
  SCOPED_TRACE(describe(r));
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.collided);
  EXPECT_GE(r.view_losses, 1);
  EXPECT_GE(r.avoidances, 1);
  EXPECT_GE(r.min_center_distance, np.avoidance.avoidance.d0 - 0.07);  // sharp box corners: the spline rounds them
}

TEST(BehaviourChain, TwoBoxesOneBehindTheOtherArePassedWithoutCircling) {
  // the two_obstacles scenario (run 8 of the benchmark): leaving the first box, the
  // goal-driven roll-out runs into the second one. Waiting for a roll-out clear of both
  // kept the robot going round the first box until max_avoidance_time; the avoidance is
  // handed over to the second box instead
  Scene s = room();
  s.box({1.94, 0.10}, 0.5, 0.6);
  s.box({3.80, -0.165}, 0.5, 0.6, 15 * M_PI / 180);
  harness::HarnessParams hp;
  hp.laser.noise = 0.005;
  const auto np = harness::defaultNavigatorParams();
  const auto r = runFrom(s, Pose2D{0.17, 0.0, 0.0}, np, hp);
  SCOPED_TRACE(describe(r));
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.collided);
  EXPECT_GE(r.avoidances, 1);
  // the way past both boxes is about 6 m; once round a box is 4 m more
  EXPECT_LT(r.path_length, 8.0);
  bool handed_over = false;
  for (const auto& t : r.transitions) handed_over |= t.cause.find("handed over") != std::string::npos;
  EXPECT_TRUE(handed_over);
}

TEST(BehaviourChain, WithoutEstimationTheVirtualLineAndTheRememberedBearingSuffice) {
  Scene s = room();
  s.box({2.6, 0.05}, 0.5, 0.6);
  harness::HarnessParams hp;
  hp.ideal_estimation = false;  // out of view: LOST
  const auto r = runFrom(s, Pose2D{0.0, 0.0, 0.0}, harness::defaultNavigatorParams(), hp);
  SCOPED_TRACE(describe(r));
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.collided);
}

TEST(BehaviourChain, SearchFindsAPosterBehindTheRobot) {
  const auto r = runFrom(room(), Pose2D{2.0, 0.0, M_PI - 0.3});
  SCOPED_TRACE(describe(r));
  const auto b = behaviours(r);
  EXPECT_NE(std::find(b.begin(), b.end(), Behaviour::kSearch), b.end());
  EXPECT_TRUE(r.reached);
}

TEST(BehaviourChain, SearchIsBoundedWhenThereIsNoPoster) {
  // the poster far above the camera's view: never seen; a full turn, then FAILED
  Navigator nav(harness::defaultNavigatorParams());
  harness::Poster high;
  high.center = Vec3(6.44, 0.0, 30.0);
  harness::HarnessParams hp;
  hp.max_time = 120;
  harness::Harness h(room(), high, kGoal, CameraMount{0, 0, 0.9}, 0.25, hp);
  const auto r = h.run(nav, Pose2D{0, 0, 0});
  EXPECT_EQ(r.final_behaviour, Behaviour::kFailed);
  EXPECT_NE(r.failure.find("not found"), std::string::npos) << r.failure;
  EXPECT_LT(r.path_length, 0.01);  // it only turned
}

// ---- inputs fed by hand ------------------------------------------------------------------

namespace {

/// A navigator driving towards the poster, with all inputs fresh at `t`.
struct Fed {
  NavigatorParams np = harness::defaultNavigatorParams();
  Navigator nav{np};
  harness::Harness h{room(), harness::Poster{}, kGoal, CameraMount{0, 0, 0.9}, 0.25, harness::HarnessParams{}};
  Pose2D pose{2.0, 0.1, 0.0};
  double t = 0;
  NavigatorOutput last;
  void step(bool odom = true, bool laser = true, bool camera = true) {
    if (odom) nav.onOdometry(OdometrySample{t, pose, last.command.v, last.command.w});
    if (laser) nav.onObstacles(h.sense(pose, t));
    if (camera) nav.onTarget(h.observe(pose, t, true));
    last = nav.update(t);
    pose = vs_nav_obstacles::unicycleStep(pose, last.command.v, last.command.w, 0.1);
    t += 0.1;
  }
};

}  // namespace

TEST(Inputs, EachMissingInputStopsTheRobotAndIsNamed) {
  for (const std::string which : {"odometry", "laser", "camera"}) {
    SCOPED_TRACE(which);
    Fed f;
    for (int i = 0; i < 30; ++i) f.step();
    ASSERT_EQ(f.nav.behaviour(), Behaviour::kGoalDriven);
    ASSERT_GT(f.last.command.v, 0.1);
    for (int i = 0; i < 15; ++i) f.step(which != "odometry", which != "laser", which != "camera");
    EXPECT_NE(f.last.missing.find(which), std::string::npos) << f.last.missing;
    EXPECT_EQ(f.last.command.v, 0.0);
    EXPECT_EQ(f.last.command.w, 0.0);
    EXPECT_EQ(f.last.controller, "stop (missing input)");
    // it comes back: the robot moves again
    for (int i = 0; i < 10; ++i) f.step();
    EXPECT_TRUE(f.last.missing.empty());
    EXPECT_GT(f.last.command.v, 0.0);
  }
}

TEST(Inputs, NothingAtAllMeansStandingStill) {
  Navigator nav(harness::defaultNavigatorParams());
  for (int i = 0; i < 20; ++i) {
    const auto out = nav.update(0.1 * i);
    EXPECT_EQ(out.command.v, 0.0);
    EXPECT_EQ(out.command.w, 0.0);
    EXPECT_EQ(out.missing, "odometry, laser, camera");
  }
}

TEST(Inputs, MissingForTooLongFails) {
  Fed f;
  f.np.max_missing_time = 2.0;
  f.nav = Navigator(f.np);
  for (int i = 0; i < 20; ++i) f.step();
  for (int i = 0; i < 40; ++i) f.step(true, false, true);
  EXPECT_EQ(f.nav.behaviour(), Behaviour::kFailed);
  EXPECT_NE(f.last.failure.find("laser missing"), std::string::npos) << f.last.failure;
}

TEST(Inputs, BadInputsAreRefusedWithAReason) {
  Navigator nav(harness::defaultNavigatorParams());
  EXPECT_NE(nav.onOdometry(OdometrySample{0.0, Pose2D{NAN, 0, 0}, 0, 0}), "");
  EXPECT_EQ(nav.onOdometry(OdometrySample{1.0, Pose2D{0, 0, 0}, 0, 0}), "");
  EXPECT_NE(nav.onOdometry(OdometrySample{0.5, Pose2D{0, 0, 0}, 0, 0}).find("backwards"), std::string::npos);
  TargetObservation t;
  t.stamp = 1.0;
  t.status = TargetState::kTracking;
  t.corners = {{0, 0}, {0.1, 0}, {0.1, 0.1}};
  EXPECT_NE(nav.onTarget(t).find("4 corners"), std::string::npos);
  t.corners.push_back({INFINITY, 0});
  EXPECT_NE(nav.onTarget(t).find("non-finite"), std::string::npos);
  t.corners.back() = {0, 0.1};
  t.plane = Plane{Vec3(0, 0, 1), -1.0};  // behind the camera: the plane is dropped, the target kept
  EXPECT_EQ(nav.onTarget(t), "");
  ObstacleObservation o;
  o.stamp = 10.0;  // no odometry then
  ObstacleModel m;
  m.points.emplace_back(1.0, 0.0);
  m.spline = vs_nav_obstacles::BSpline::interpolate(m.points);
  o.obstacles.push_back(m);
  EXPECT_NE(nav.onObstacles(o).find("no odometry"), std::string::npos);
  const auto out = nav.update(1.0);
  EXPECT_FALSE(out.rejected.empty());
}

TEST(Inputs, GarbageNeverGivesANonFiniteOrUnlimitedCommand) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-10, 10);
  auto maybe = [&](double v) {
    const int k = rng() % 20;
    return k == 0 ? NAN : (k == 1 ? INFINITY : (k == 2 ? 1e300 : v));
  };
  const auto np = harness::defaultNavigatorParams();
  Navigator nav(np);
  Command last;
  for (int i = 0; i < 3000; ++i) {
    const double t = 0.05 * i;
    nav.onOdometry(OdometrySample{t, Pose2D{maybe(U(rng)), maybe(U(rng)), maybe(U(rng))}, maybe(U(rng)), maybe(U(rng))});
    TargetObservation tg;
    tg.stamp = t;
    tg.status = static_cast<TargetState>(rng() % 4);
    if (tg.status == TargetState::kTracking || tg.status == TargetState::kEstimated)
      for (int c = 0; c < 4; ++c) tg.corners.emplace_back(maybe(U(rng) / 10), maybe(U(rng) / 10));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) tg.H_N(r, c) = maybe(U(rng));
    if (rng() % 2) tg.plane = Plane{Vec3(0, 0, 1), maybe(std::abs(U(rng)))};
    nav.onTarget(tg);
    ObstacleObservation o;
    o.stamp = t;
    for (int k = 0; k < 3; ++k) {
      ObstacleModel m;
      for (int p = 0; p < 5; ++p) m.points.emplace_back(maybe(U(rng) / 3), maybe(U(rng) / 3));
      m.spline = vs_nav_obstacles::BSpline::interpolate(m.points);
      o.obstacles.push_back(m);
    }
    nav.onObstacles(o);
    const auto out = nav.update(t);
    ASSERT_TRUE(out.command.finite());
    ASSERT_LE(std::abs(out.command.v), np.safety.v_max + 1e-12);
    ASSERT_LE(std::abs(out.command.w), np.safety.w_max + 1e-12);
    if (!out.emergency_stop) {
      ASSERT_LE(std::abs(out.command.v - last.v), np.safety.acc_v * 0.05 + 1e-9);
    }
    last = out.command;
  }
}

TEST(Safety, EmergencyStopWhenSomethingAppearsInFront) {
  Fed f;
  for (int i = 0; i < 30; ++i) f.step();
  ASSERT_GT(f.last.command.v, 0.1);
  // a person steps in 0.35 m ahead: the laser's points, straight into the obstacle list
  ObstacleObservation o;
  o.stamp = f.t;
  ObstacleModel m;
  for (int i = -3; i <= 3; ++i) m.points.emplace_back(0.35, 0.03 * i);
  m.spline = vs_nav_obstacles::BSpline::interpolate(m.points);
  o.obstacles.push_back(m);
  f.nav.onOdometry(OdometrySample{f.t, f.pose, f.last.command.v, f.last.command.w});
  f.nav.onTarget(f.h.observe(f.pose, f.t, true));
  ASSERT_EQ(f.nav.onObstacles(o), "");
  const auto out = f.nav.update(f.t);
  EXPECT_TRUE(out.emergency_stop);
  EXPECT_EQ(out.command.v, 0.0);
}

TEST(Validation, NavigatorParametersAreChecked) {
  auto np = harness::defaultNavigatorParams();
  np.thr_hc = 2.0;
  EXPECT_THROW(Navigator{np}, std::invalid_argument);
  np = harness::defaultNavigatorParams();
  np.avoidance.avoidance.d0 = 0.2;  // inside the robot
  try {
    Navigator n(np);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("d0"), std::string::npos);
  }
}

TEST(Safety, BlindPositioningIsCheckedOnItsOwnRollOut) {
  // two_obstacles run 7: positioning went on blind (poster out of view, on odometry) while
  // collision prediction rolled out the re-acquisition turn instead; the roll-out saw
  // nothing, the emergency stop held the robot in front of a box for 100 s. Here: the
  // positioning begins in view, then the poster is lost with a box in the way
  NavigatorParams np = harness::defaultNavigatorParams();
  Navigator nav(np);
  Scene boxed = room();
  boxed.box({4.0, -0.35}, 0.3, 0.3);
  harness::Harness seen(room(), harness::Poster{}, kGoal, np.mount, 0.25, harness::HarnessParams{});
  harness::Harness blocked(boxed, harness::Poster{}, kGoal, np.mount, 0.25, harness::HarnessParams{});
  Pose2D pose{3.2, 0.25, -0.45};
  NavigatorOutput out;
  double t = 0;
  auto step = [&](harness::Harness& h, bool tracking) {
    nav.onOdometry(OdometrySample{t, pose, out.command.v, out.command.w});
    nav.onObstacles(h.sense(pose, t));
    TargetObservation o = h.observe(pose, t, true);
    if (!tracking) o = TargetObservation{t, TargetState::kLost, {}, Mat3::Identity(), std::nullopt};
    nav.onTarget(o);
    out = nav.update(t);
    pose = vs_nav_obstacles::unicycleStep(pose, out.command.v, out.command.w, 0.1);
    t += 0.1;
  };
  for (int i = 0; i < 10; ++i) step(seen, true);
  ASSERT_EQ(nav.behaviour(), Behaviour::kGoalDriven);
  ASSERT_EQ(out.controller.rfind("positioning", 0), 0u) << out.controller;
  // the first blind cycle: the roll-out is the positioning's, driving on (0.25 m/s), not a
  // turn in place, and it runs into the box
  step(blocked, false);
  ASSERT_GE(out.predicted.size(), 6u);
  EXPECT_GT(std::hypot(out.predicted[5].x - out.predicted[0].x, out.predicted[5].y - out.predicted[0].y), 0.15);
  EXPECT_TRUE(out.collision_predicted);
  EXPECT_EQ(nav.behaviour(), Behaviour::kCollisionAvoidance) << out.controller;
}

TEST(Inputs, AnOdometryResetToZeroIsBridged) {
  // driving along x at 0.4 m/s, the odometry reset to zero at 2 s: what the navigator
  // uses goes on from where the robot was, so its goal and obstacles in odom stay right
  OdometryContinuity c;
  std::string what;
  Pose2D used;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.02 * i;
    const Pose2D truth{1.0 + 0.4 * t, 0.5, 0.0};
    // from 2 s on the odometry counts from zero where the robot was then (1.8, 0.5)
    const Pose2D raw = i < 100 ? truth : Pose2D{truth.x - 1.8, 0.0, 0.0};
    used = c.bridge(t, raw, 0.4, 0.0, &what);
  }
  EXPECT_EQ(c.resets(), 1);
  EXPECT_NE(what.find("odometry reset to zero"), std::string::npos) << what;
  EXPECT_NEAR(used.x, 1.0 + 0.4 * 4.0, 0.01);
  EXPECT_NEAR(used.y, 0.5, 1e-9);
  // a frozen odometry catching up is motion: kept, reported
  OdometryContinuity f;
  std::string said;
  f.bridge(0.0, Pose2D{3.0, 1.0, 0.2}, 0.0, 0.0, &said);
  const Pose2D caught = f.bridge(0.02, Pose2D{4.2, 1.0, 0.2}, 0.4, 0.0, &said);
  EXPECT_EQ(f.resets(), 0);
  EXPECT_NEAR(caught.x, 4.2, 1e-12);
  EXPECT_NE(said.find("kept"), std::string::npos) << said;
}

TEST(Inputs, TheNavigatorSaysWhenItBridgedAnOdometryReset) {
  Navigator nav(harness::defaultNavigatorParams());
  nav.onOdometry(OdometrySample{0.0, Pose2D{2.0, 1.0, 0.3}, 0.0, 0.0});
  EXPECT_EQ(nav.update(0.0).notice, "");
  EXPECT_EQ(nav.onOdometry(OdometrySample{0.02, Pose2D{0.0, 0.0, 0.0}, 0.0, 0.0}), "");
  const NavigatorOutput out = nav.update(0.02);
  EXPECT_NE(out.notice.find("odometry reset to zero"), std::string::npos) << out.notice;
  EXPECT_NEAR(out.robot.x, 2.0, 1e-9);
  EXPECT_NEAR(out.robot.theta, 0.3, 1e-9);
  EXPECT_EQ(nav.update(0.04).notice, "") << "said once";
}
