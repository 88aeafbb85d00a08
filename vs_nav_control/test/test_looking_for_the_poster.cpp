// Looking for the poster: the search looks at every heading with the robot still, finds the
// poster wherever it is; the image, not the pose, says the goal is reached; an estimate too
// uncertain to turn to sends the robot searching instead.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "vs_nav_control/harness.h"
#include "vs_nav_control/navigator.h"

using namespace vs_nav_control;
using vs_nav_obstacles::testing::Scene;

namespace {

const Pose2D kGoal{5.0, 0.0, 0.0};

Scene room() { return harness::thesisRoom(); }

std::string describe(const harness::RunResult& r) {
  std::ostringstream os;
  for (const auto& t : r.transitions) os << " [" << t.stamp << " " << toString(t.to) << ": " << t.cause << "]";
  os << " final err " << r.position_error << " m, t " << r.time;
  return os.str();
}

}  // namespace

TEST(Search, EveryHeadingIsLookedAtStill) {
  // no poster to be seen (far above the view): the search turns a full circle in steps and
  // pauses; with a quick and with a slow detector, every heading is within the half angle
  // of view of a detection made on a frame taken still, by a margin that leaves a poster
  // 0.4 rad wide wholly in the view; then FAILED, having driven nowhere
  for (const double delay : {0.3, 1.2}) {
    const NavigatorParams np = harness::defaultNavigatorParams();
    Navigator nav(np);
    harness::Poster high;
    high.center = Vec3(6.44, 0.0, 30.0);
    harness::HarnessParams hp;
    hp.detection_delay = delay;
    hp.max_time = 200;
    harness::Harness h(room(), high, kGoal, np.mount, 0.25, hp);
    const auto r = h.run(nav, Pose2D{1.0, 0.5, 0.3});
    SCOPED_TRACE(testing::Message() << "detection " << delay << " s:" << describe(r));
    EXPECT_EQ(r.final_behaviour, Behaviour::kFailed);
    EXPECT_NE(r.failure.find("not found"), std::string::npos);
    EXPECT_LT(r.path_length, 0.01);
    std::vector<double> still;
    for (const auto& d : r.detections)
      if (d.behaviour == Behaviour::kSearch && !d.moving) still.push_back(d.pose.theta);
    EXPECT_GE(still.size(), 12u);
    const double reach = np.half_fov - 0.2;
    int unseen = 0;
    for (int deg = 0; deg < 360; ++deg) {
      bool seen = false;
      for (double h_ : still) seen |= std::abs(wrapAngle(deg * M_PI / 180 - h_)) <= reach;
      unseen += !seen;
    }
    EXPECT_EQ(unseen, 0) << still.size() << " still detections";
    // each pause lasts until a detection has looked (the navigator asks for it), not the
    // whole search.pause: the turns, then per pause about the detection's time
    double began = -1;
    for (const auto& tr : r.transitions)
      if (tr.to == Behaviour::kSearch) began = tr.stamp;
    const double pauses = std::ceil(np.search.max_angle / np.search.step) + 1;
    const double bound = np.search.max_angle / np.search.speed + pauses * (2 * delay + np.search.settle + 0.5);
    EXPECT_LT(r.time - began, bound);
    std::printf("detection %.1f s: %zu detections on still frames, the search took %.1f s (bound %.1f s)\n", delay,
                still.size(), r.time - began, bound);
  }
}

TEST(Search, FindsThePosterWhereverItIs) {
  // the poster at every bearing round the robot, a slow detector (1 s): found, goal reached
  for (int k = 0; k < 8; ++k) {
    const double yaw = -M_PI + k * M_PI / 4 + 0.2;
    harness::HarnessParams hp;
    hp.detection_delay = 1.0;
    Navigator nav(harness::defaultNavigatorParams());
    harness::Harness h(room(), harness::Poster{}, kGoal, CameraMount{0, 0, 0.9}, 0.25, hp);
    const auto r = h.run(nav, Pose2D{2.0, 0.3, yaw});
    SCOPED_TRACE(testing::Message() << "start yaw " << yaw << describe(r));
    EXPECT_TRUE(r.reached);
  }
}

namespace {

/// A navigator fed by hand near the goal: odometry and laser true, the target as `lie`
/// makes it from the truth.
struct NearGoal {
  NavigatorParams np = harness::defaultNavigatorParams();
  Navigator nav{np};
  harness::Harness h{room(), harness::Poster{}, kGoal, CameraMount{0, 0, 0.9}, 0.25, harness::HarnessParams{}};
  double t = 0;
  NavigatorOutput step(const Pose2D& pose, const std::function<void(TargetObservation&)>& lie = {}) {
    nav.onOdometry(OdometrySample{t, pose, 0.0, 0.0});
    nav.onObstacles(h.sense(pose, t));
    TargetObservation o = h.observe(pose, t, true, t);
    if (lie) lie(o);
    nav.onTarget(o);
    const NavigatorOutput out = nav.update(t);
    t += 0.05;
    return out;
  }
};

}  // namespace

TEST(GoalCheck, APoseAtTheGoalThatTheImageContradictsIsNoSuccess) {
  // 30 cm beside the goal and 6° off; the tracked corners say so, but the homography (and
  // so the pose from it) says "at the goal": the positioning ends, the image refuses it,
  // again and again, and the navigator fails saying why, never GOAL_REACHED
  NearGoal g;
  const Pose2D beside{kGoal.x, kGoal.y + 0.3, 0.1};
  g.step(Pose2D{3.5, 0.0, 0.0});  // s*: from a true view
  bool reached = false;
  NavigatorOutput out;
  for (int k = 0; k < 200 && g.nav.behaviour() != Behaviour::kFailed; ++k) {
    out = g.step(beside, [](TargetObservation& o) { o.H_N = Mat3::Identity(); });
    reached |= g.nav.behaviour() == Behaviour::kGoalReached;
  }
  EXPECT_FALSE(reached);
  EXPECT_EQ(g.nav.behaviour(), Behaviour::kFailed);
  EXPECT_EQ(g.nav.goalRefusals(), g.np.reached_max_refusals + 1);
  const std::string why = g.nav.transitions().back().cause;
  EXPECT_NE(why.find("the pose says at the goal"), std::string::npos) << why;
  EXPECT_NE(why.find("feature error"), std::string::npos) << why;
}

TEST(GoalCheck, TheImageConfirmsTheGoal) {
  // truly at the goal: GOAL_REACHED with the image's feature error in the cause
  NearGoal g;
  g.step(Pose2D{3.5, 0.0, 0.0});
  for (int k = 0; k < 200 && g.nav.behaviour() != Behaviour::kGoalReached; ++k) g.step(kGoal);
  ASSERT_EQ(g.nav.behaviour(), Behaviour::kGoalReached);
  EXPECT_NE(g.nav.transitions().back().cause.find("feature error 0.0000"), std::string::npos)
      << g.nav.transitions().back().cause;
  EXPECT_EQ(g.nav.goalRefusals(), 0);
}

TEST(GoalCheck, OnlyAnImageTakenStillConfirms) {
  // at the goal, the images reaching the navigator 0.15 s after they were taken: the stop
  // comes first, then the navigator stands still until an image stamped reached/settle s
  // after it has come, and only that one confirms
  NearGoal g;
  const double lag = 0.15;
  g.step(Pose2D{3.5, 0.0, 0.0});
  double stopped = -1, moved_while_waiting = 0;
  for (int k = 0; k < 200 && g.nav.behaviour() != Behaviour::kGoalReached; ++k) {
    const double t = g.t;
    const NavigatorOutput out = g.step(kGoal, [&](TargetObservation& o) { o.stamp = t - lag; });
    if (out.goal_check.find("waiting for an image taken still") != std::string::npos) {
      if (stopped < 0) stopped = t;
      moved_while_waiting += std::abs(out.command.v) + std::abs(out.command.w);
    }
  }
  ASSERT_EQ(g.nav.behaviour(), Behaviour::kGoalReached);
  ASSERT_GE(stopped, 0.0) << "never waited for a still image";
  EXPECT_LT(moved_while_waiting, 1e-9);
  EXPECT_GE(g.nav.transitions().back().stamp, stopped + g.np.reached_settle + lag - 1e-9);
}

TEST(GoalCheck, AtTheGoalOnAnEstimateTheNavigatorWaitsForTheImage) {
  // at the goal by an estimate (not tracked): no GOAL_REACHED; still, asking for detection,
  // then back to recognising the poster
  NearGoal g;
  g.step(Pose2D{3.5, 0.0, 0.0});
  bool reached = false, asked = false, moved = false;
  for (int k = 0; k < 200 && g.nav.behaviour() == Behaviour::kGoalDriven; ++k) {
    const NavigatorOutput out = g.step(kGoal, [](TargetObservation& o) { o.status = TargetState::kEstimated; });
    reached |= out.behaviour == Behaviour::kGoalReached;
    if (out.goal_check.find("waiting") != std::string::npos) {
      asked |= out.request_detection;
      moved |= out.command.v != 0.0 || out.command.w != 0.0;
    }
  }
  EXPECT_FALSE(reached);
  EXPECT_TRUE(asked);
  EXPECT_FALSE(moved);
  EXPECT_EQ(g.nav.behaviour(), Behaviour::kObjectRecognition);
  EXPECT_NE(g.nav.transitions().back().cause.find("cannot confirm"), std::string::npos)
      << g.nav.transitions().back().cause;
}

TEST(Reacquisition, OnlyWhileTheEstimateIsPlausible) {
  // the poster leaves the view (a turn away) while driving: re-acquisition turns back to a
  // plausible estimate, a search starts where the estimate's bearing is too uncertain
  for (const double sigma : {0.1, 1.0}) {
    NearGoal g;
    Pose2D pose{2.0, 0.0, 0.0};
    g.step(pose);
    ASSERT_EQ(g.nav.behaviour(), Behaviour::kGoalDriven);
    pose.theta = 1.5;  // the poster out of view
    for (int k = 0; k < 60 && g.nav.behaviour() == Behaviour::kGoalDriven; ++k)
      g.step(pose, [sigma](TargetObservation& o) {
        o.status = TargetState::kEstimated;
        o.bearing_sigma = sigma;
      });
    const Behaviour expected = sigma < g.np.reacquisition_max_sigma ? Behaviour::kTargetReacquisition : Behaviour::kSearch;
    EXPECT_EQ(g.nav.behaviour(), expected) << g.nav.transitions().back().cause;
    if (expected == Behaviour::kSearch) {
      EXPECT_NE(g.nav.transitions().back().cause.find("too uncertain"), std::string::npos);
    }
    // the navigator looks for the poster in both
    const NavigatorOutput out = g.step(pose, [sigma](TargetObservation& o) {
      o.status = TargetState::kEstimated;
      o.bearing_sigma = sigma;
    });
    EXPECT_TRUE(out.request_detection);
  }
}
