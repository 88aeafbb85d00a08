// The positioning schemes on the relative pose, kinematically (no camera).
#include <gtest/gtest.h>

#include <deque>

#include "vs_nav_control/positioning.h"
#include "vs_nav_obstacles/collision.h"

using namespace vs_nav_control;

namespace {

struct PoseRun {
  bool done = false;
  Pose2D final;
  double max_abs_heading = 0;  ///< the largest |θ| on the way (the poster's bearing budget)
  bool fell_back = false;      ///< the axis scheme handed over to the four steps
  int steps = 0;
};

PoseRun drive(PositioningScheme scheme, Pose2D q, double dt = 0.05, double max_time = 120) {
  PositioningController pc(scheme, PositioningParams{});
  PoseRun r;
  for (double t = 0; t < max_time; t += dt) {
    bool done = false;
    const Command c = pc.compute(q, done);
    if (done) {
      r.done = true;
      break;
    }
    EXPECT_FALSE(pc.failed());
    if (pc.failed()) break;
    r.fell_back = r.fell_back || pc.fellBack();
    q = vs_nav_obstacles::unicycleStep(q, c.v, c.w, dt);
    r.max_abs_heading = std::max(r.max_abs_heading, std::abs(q.theta));
    ++r.steps;
  }
  r.final = q;
  return r;
}

}  // namespace

TEST(Positioning, AxisReachesTheGoalWithABoundedHeading) {
  const PositioningParams p;
  for (double x : {-2.0, -1.0, -0.4})
    for (double y : {-0.5, -0.1, 0.0, 0.2, 0.5})
      for (double th : {-0.2, 0.0, 0.15}) {
        SCOPED_TRACE(testing::Message() << x << " " << y << " " << th);
        const auto r = drive(PositioningScheme::kAxis, Pose2D{x, y, th});
        ASSERT_TRUE(r.done);
        EXPECT_LT(std::hypot(r.final.x, r.final.y), p.position_tolerance);
        EXPECT_LT(std::abs(r.final.theta), p.heading_tolerance);
        // the heading never leaves the bound by more than the initial error's overshoot —
        // unless the robot arrives far beside the goal and the four steps take over
        const bool far_beside = x > -0.5 && std::abs(y) >= 0.5;
        EXPECT_EQ(r.fell_back, far_beside);
        if (!r.fell_back) {
          EXPECT_LT(r.max_abs_heading, std::max(std::abs(th), p.max_heading) + 0.05);
        }
      }
}

TEST(Positioning, AxisBacksUpWhenItArrivesBesideTheGoal) {
  // beside the goal, nearly on its abscissa: it cannot slide sideways, so it backs up along
  // a line-of-sight path and comes in again
  const auto r = drive(PositioningScheme::kAxis, Pose2D{-0.05, 0.12, 0.0});
  ASSERT_TRUE(r.done);
  EXPECT_LT(std::hypot(r.final.x, r.final.y), 0.01);
  // and from past the goal it reverses onto it
  const auto past = drive(PositioningScheme::kAxis, Pose2D{0.4, -0.05, 0.05});
  ASSERT_TRUE(past.done);
  EXPECT_LT(std::hypot(past.final.x, past.final.y), 0.01);
}

TEST(Positioning, FourStepReachesTheGoal) {
  const PositioningParams p;
  for (double x : {-1.5, -0.5, 0.3})
    for (double y : {-0.4, 0.0, 0.3})
      for (double th : {-0.3, 0.1}) {
        SCOPED_TRACE(testing::Message() << x << " " << y << " " << th);
        const auto r = drive(PositioningScheme::kFourStep, Pose2D{x, y, th});
        ASSERT_TRUE(r.done);
        EXPECT_LT(std::hypot(r.final.x, r.final.y), p.position_tolerance);
        EXPECT_LT(std::abs(r.final.theta), p.heading_tolerance);
      }
}

TEST(Positioning, FourStepGoesThroughItsSteps) {
  PositioningController pc(PositioningScheme::kFourStep, PositioningParams{});
  Pose2D q{-1.0, 0.4, 0.0};
  std::vector<int> steps;
  for (int i = 0; i < 4000; ++i) {
    bool done = false;
    const Command c = pc.compute(q, done);
    if (done) break;
    if (steps.empty() || steps.back() != pc.step()) steps.push_back(pc.step());
    q = vs_nav_obstacles::unicycleStep(q, c.v, c.w, 0.05);
  }
  EXPECT_EQ(steps, (std::vector<int>{1, 2, 3, 4}));
  // step 1 faces the axis: the robot left of it turns to -90°
}

TEST(Positioning, NoneNeverMoves) {
  PositioningController pc(PositioningScheme::kNone, PositioningParams{});
  bool done = true;
  const Command c = pc.compute(Pose2D{-1, 0.2, 0.1}, done);
  EXPECT_FALSE(done);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_EQ(c.w, 0.0);
}

TEST(Positioning, EndsWhenTheEstimateKeepsArrivingJustBesideTheGoal) {
  // the pose estimate re-biases sideways by 1.5-2 cm each time the motion reverses (as the
  // homography's pose does between approaches): the back-ups never bring the lateral error
  // under position_tolerance and the four steps skip errors under lateral_tolerance. Both
  // schemes must still end, settled, with the heading aligned — never stop short forever.
  const PositioningParams p;
  for (auto scheme : {PositioningScheme::kAxis, PositioningScheme::kFourStep}) {
    SCOPED_TRACE(toString(scheme));
    PositioningController pc(scheme, p);
    const double biases[] = {0.02, -0.015, 0.018, -0.02, 0.016, -0.017};
    int reversal = 0;
    double last_v = 0;
    Pose2D q{-0.8, 0.05, 0.05};
    bool done = false;
    Pose2D seen = q;
    for (double t = 0; t < 300 && !done; t += 0.05) {
      seen = q;
      seen.y += biases[reversal % 6];
      const Command c = pc.compute(seen, done);
      if (done) break;
      if (c.v * last_v < 0) ++reversal;
      if (c.v != 0) last_v = c.v;
      q = vs_nav_obstacles::unicycleStep(q, c.v, c.w, 0.05);
    }
    ASSERT_TRUE(done);
    EXPECT_TRUE(pc.settled() || std::hypot(seen.x, seen.y) < p.position_tolerance);
    EXPECT_LT(std::hypot(seen.x, seen.y), 2 * p.lateral_tolerance);
    EXPECT_LT(std::abs(seen.theta), p.heading_tolerance);
  }
}

TEST(Positioning, EndsWhenTheEstimateShiftsDuringTheFinalRotation) {
  // nav_narrow_gap (rostest), 2 of 14 runs: the axis scheme arrived within position_tolerance
  // and began its final rotation; the homography's pose then shifted to 1.2-2 cm as the
  // heading changed. Step 2 holds up to 2 × position_tolerance (no new approach for that),
  // but ending needed ρ < position_tolerance: rotation done, never done, for ever
  const PositioningParams p;
  PositioningController pc(PositioningScheme::kAxis, p);
  bool done = false;
  Pose2D q{-0.003, 0.002, 0.3};
  pc.compute(q, done);  // on the goal's abscissa within the tolerance: the final rotation
  ASSERT_FALSE(done);
  ASSERT_EQ(pc.step(), 2);
  for (int i = 0; i < 400 && !done; ++i) {
    Pose2D seen = q;
    seen.y += 0.014 * std::min(1.0, i / 20.0);  // the estimate drifts sideways by 1.4 cm
    const Command c = pc.compute(seen, done);
    EXPECT_EQ(c.v, 0.0);
    q.theta += c.w * 0.05;
  }
  EXPECT_TRUE(done);
  EXPECT_LT(std::abs(q.theta), p.heading_tolerance);
}

TEST(Positioning, SphericalSchemeReachesTheGoalFromAnyHeading) {
  // §3.6.4.5 on spherical features: from behind, beside, and facing away from the poster
  // (its virtual points behind the image plane), within the tolerances
  const PositioningParams p;
  for (const Pose2D q0 : {Pose2D{-1.5, 0.4, 0.1}, Pose2D{-0.8, -0.6, -0.3}, Pose2D{-1.2, 0.9, 2.0},
                          Pose2D{-0.5, -0.3, -2.8}, Pose2D{0.3, 0.2, 0.0}, Pose2D{-1.0, 0.002, 0.0}}) {
    SCOPED_TRACE(testing::Message() << q0.x << " " << q0.y << " " << q0.theta);
    const auto r = drive(PositioningScheme::kSpherical, q0, 0.05, 200);
    ASSERT_TRUE(r.done);
    EXPECT_LT(std::hypot(r.final.x, r.final.y), 2 * p.position_tolerance);
    EXPECT_LT(std::abs(r.final.theta), p.heading_tolerance);
  }
  bool ok = false;
  EXPECT_EQ(parsePositioning("spherical", &ok), PositioningScheme::kSpherical);
  EXPECT_TRUE(ok);
}

TEST(Positioning, ALateralErrorAtTheToleranceIsNotAnEndlessDither) {
  // gallery_wide_poster (benchmark seed 1004, and once in CI): the robot stopped 3.04 cm
  // beside the goal, on its abscissa: lateral_tolerance itself. The homography's lateral
  // error shifts a few mm with the heading, so it crossed the tolerance both ways as the
  // robot turned: "beside the goal: the four steps" started the turn towards the axis, a
  // few degrees later "on the axis: skip steps 1-2" turned it back, and again, 130 s of
  // 2-9° kicks until the scenario's timeout. Every scheme that can end in the four steps
  // must end: a decision to go onto the axis is kept until the robot is there, and the
  // estimate is delayed (0.3 s) as the camera's is.
  const PositioningParams p;
  for (auto scheme : {PositioningScheme::kFourStep, PositioningScheme::kSpherical}) {
    for (const double side : {-1.0, 1.0}) {
      SCOPED_TRACE(testing::Message() << toString(scheme) << " side " << side);
      PositioningController pc(scheme, p);
      Pose2D q{0.001, side * 1.015 * p.lateral_tolerance, 0.0};
      std::deque<Pose2D> delayed(6, q);  // 0.3 s at 20 Hz
      Pose2D offset;                     // the estimate's error, frozen while out of view
      bool done = false;
      int turns_towards_axis = 0, last_step = -1;
      double t = 0;
      for (; t < 120 && !done; t += 0.05) {
        const Pose2D old = delayed.front();
        delayed.pop_front();
        delayed.push_back(q);
        // in view (|θ| < 0.4): the lateral error shrinks by 2.5 mm per 0.1 rad turned towards
        // the axis; out of view the odometry carries the last in-view error
        if (std::abs(old.theta) < 0.4) offset = Pose2D{0.0, -side * 0.025 * std::max(0.0, -side * old.theta), 0.0};
        const Pose2D seen{old.x + offset.x, old.y + offset.y, old.theta + offset.theta};
        const Command c = pc.compute(seen, done);
        if (done) break;
        if (pc.step() == 1 && last_step != 1) ++turns_towards_axis;
        last_step = pc.step();
        q = vs_nav_obstacles::unicycleStep(q, c.v, c.w, 0.05);
      }
      EXPECT_TRUE(done) << "still positioning after " << t << " s, " << turns_towards_axis << " turns towards the axis";
      EXPECT_LE(turns_towards_axis, 2);
      EXPECT_LT(std::hypot(q.x, q.y), 2 * p.lateral_tolerance);
      EXPECT_LT(std::abs(q.theta), 2 * p.heading_tolerance);
    }
  }
}
