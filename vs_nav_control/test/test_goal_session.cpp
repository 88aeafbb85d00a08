// The goal's life through the action: idle publishes nothing, the detector's answer is
// awaited, a goal ends once, a cancel or a new goal stops the robot at once.
#include <gtest/gtest.h>

#include "vs_nav_control/goal_session.h"

using namespace vs_nav_control;

TEST(GoalSession, IdleCommandsNothing) {
  GoalSession s;
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(s.active());
    const auto c = s.cycle(0.05 * i);
    EXPECT_FALSE(c.publish_stop);
    EXPECT_FALSE(c.ended);
  }
}

TEST(GoalSession, AGoalRunsOnceTheDetectorAcceptsItsReferenceAndEndsOnce) {
  GoalSession s;
  const auto id = s.begin(1.0);
  EXPECT_EQ(id, 1u);
  EXPECT_EQ(s.state(), GoalSession::State::kWaitingForReference);
  EXPECT_FALSE(s.active());  // no command before the detector has the reference
  s.onReferenceStatus(7, true, "", 1.1);  // another goal's answer: ignored
  EXPECT_FALSE(s.active());
  s.onReferenceStatus(id, true, "", 1.2);
  EXPECT_TRUE(s.active());
  EXPECT_FALSE(s.cycle(1.3, Behaviour::kGoalDriven, "").ended);
  EXPECT_NEAR(s.elapsed(11.2), 10.0, 1e-9);
  const auto c = s.cycle(20.0, Behaviour::kGoalReached, "");
  ASSERT_TRUE(c.ended);
  EXPECT_EQ(c.ended->outcome, GoalOutcome::kGoalReached);
  EXPECT_FALSE(c.publish_stop);  // the navigator's own last command was the zero
  EXPECT_FALSE(s.active());
  const auto after = s.cycle(20.05);
  EXPECT_FALSE(after.ended);
  EXPECT_FALSE(after.publish_stop);  // then silence
}

TEST(GoalSession, FailuresCarryTheirReason) {
  GoalSession s(5.0);
  auto id = s.begin(0.0);
  s.onReferenceStatus(id, false, "12 SIFT features in the region, 8 needed", 0.5);
  auto c = s.cycle(0.5);
  ASSERT_TRUE(c.ended);
  EXPECT_EQ(c.ended->outcome, GoalOutcome::kFailed);
  EXPECT_NE(c.ended->reason.find("12 SIFT features"), std::string::npos);
  EXPECT_FALSE(c.publish_stop);  // it never moved
  // no answer at all
  id = s.begin(1.0);
  EXPECT_FALSE(s.cycle(5.9).ended);
  c = s.cycle(6.1);
  ASSERT_TRUE(c.ended);
  EXPECT_NE(c.ended->reason.find("did not answer"), std::string::npos);
  // the navigator fails
  id = s.begin(10.0);
  s.onReferenceStatus(id, true, "", 10.1);
  c = s.cycle(30.0, Behaviour::kFailed, "search: no poster after a full turn");
  ASSERT_TRUE(c.ended);
  EXPECT_EQ(c.ended->outcome, GoalOutcome::kFailed);
  EXPECT_EQ(c.ended->reason, "search: no poster after a full turn");
}

TEST(GoalSession, CancelAndPreemptionStopTheRobotAtOnce) {
  GoalSession s;
  auto id = s.begin(0.0);
  s.onReferenceStatus(id, true, "", 0.1);
  s.cancel("cancelled by the client");
  EXPECT_FALSE(s.active());  // the navigator stops being updated at once
  auto c = s.cycle(0.2);
  EXPECT_TRUE(c.publish_stop);
  ASSERT_TRUE(c.ended);
  EXPECT_EQ(c.ended->outcome, GoalOutcome::kPreempted);
  EXPECT_FALSE(s.cycle(0.25).publish_stop);  // one zero, then silence
  // a new goal preempts the running one: it ends PREEMPTED, the robot stops until the new
  // reference is accepted
  id = s.begin(1.0);
  s.onReferenceStatus(id, true, "", 1.1);
  std::optional<GoalEnd> old;
  const auto id2 = s.begin(2.0, &old);
  ASSERT_TRUE(old);
  EXPECT_EQ(old->outcome, GoalOutcome::kPreempted);
  EXPECT_EQ(id2, id + 1);
  EXPECT_FALSE(s.active());
  c = s.cycle(2.05);
  EXPECT_TRUE(c.publish_stop);
  EXPECT_FALSE(c.ended);  // the new goal has not ended
  s.onReferenceStatus(id, true, "", 2.1);  // the old goal's late answer
  EXPECT_FALSE(s.active());
  s.onReferenceStatus(id2, true, "", 2.2);
  EXPECT_TRUE(s.active());
  // a goal that cannot go on fails with the reason, the robot stopped
  const auto id3 = s.begin(3.0);
  s.onReferenceStatus(id3, true, "", 3.1);
  s.fail("the camera's mounting is unknown");
  c = s.cycle(3.2);
  ASSERT_TRUE(c.ended);
  EXPECT_EQ(c.ended->outcome, GoalOutcome::kFailed);
  EXPECT_EQ(c.ended->reason, "the camera's mounting is unknown");
  EXPECT_TRUE(c.publish_stop);
  // cancelling while idle does nothing
  GoalSession idle;
  idle.cancel("x");
  EXPECT_FALSE(idle.cycle(0).ended);
}

TEST(GoalSession, GoalsAreCheckedBeforeTheyAreSent) {
  GoalRequest g;
  g.image_width = 640;
  g.image_height = 480;
  EXPECT_TRUE(validate(g).empty());
  g.region = {10, 10, 100, 10, 100, 100, 10, 100};
  g.poster_size = {0.5, 0.7};
  EXPECT_TRUE(validate(g).empty());
  GoalRequest bad = g;
  bad.image_width = 20;
  EXPECT_NE(validate(bad).find("too small"), std::string::npos);
  bad = g;
  bad.region = {1, 2, 3};
  EXPECT_NE(validate(bad).find("region"), std::string::npos);
  bad = g;
  bad.region[3] = std::nan("");
  EXPECT_NE(validate(bad).find("region"), std::string::npos);
  bad = g;
  bad.poster_size = {0.5, -1};
  EXPECT_NE(validate(bad).find("poster_size"), std::string::npos);
  bad = g;
  bad.position_tolerance = -0.1;
  EXPECT_NE(validate(bad).find("position_tolerance"), std::string::npos);
  // tolerances given replace the navigator's
  NavigatorParams d;
  g.position_tolerance = 0.03;
  const auto p = paramsForGoal(d, g);
  EXPECT_DOUBLE_EQ(p.positioning_params.position_tolerance, 0.03);
  EXPECT_DOUBLE_EQ(p.positioning_params.heading_tolerance, d.positioning_params.heading_tolerance);
}

TEST(GoalSession, TheLaunchsReferenceRunsAtOnceAsGoalZero) {
  GoalSession s;
  s.startLaunchReference(0.0);
  EXPECT_TRUE(s.active());
  EXPECT_EQ(s.goalId(), 0u);
  const auto c = s.cycle(50.0, Behaviour::kGoalReached, "");
  ASSERT_TRUE(c.ended);
  EXPECT_EQ(c.ended->outcome, GoalOutcome::kGoalReached);
  EXPECT_FALSE(s.active());
  // a goal sent later is goal 1
  EXPECT_EQ(s.begin(60.0), 1u);
}

TEST(GoalSession, FeedbackAt5HzWhileDrivingAnd2HzWhileWaitingNoneWhenIdle) {
  GoalSession s;
  EXPECT_FALSE(s.feedbackDue(0.0));  // idle
  s.begin(1.0);
  EXPECT_TRUE(s.feedbackDue(1.0));   // waiting for the detector: 2 Hz
  EXPECT_FALSE(s.feedbackDue(1.3));
  EXPECT_TRUE(s.feedbackDue(1.5));
  s.onReferenceStatus(1, true, "", 1.6);
  s.cycle(1.6);
  EXPECT_TRUE(s.active());
  EXPECT_TRUE(s.feedbackDue(1.75));  // driving: 5 Hz
  EXPECT_FALSE(s.feedbackDue(1.85));
  EXPECT_TRUE(s.feedbackDue(1.97));
  const GoalError unknown = goalError(std::nullopt);
  EXPECT_EQ(unknown.distance, -1.0);
  const GoalError e = goalError(Pose2D{3.0, -4.0, 0.2});
  EXPECT_DOUBLE_EQ(e.distance, 5.0);
  EXPECT_DOUBLE_EQ(e.heading, 0.2);
}

TEST(GoalSession, AMissingPrerequisiteIsAwaitedThenFailsTheGoalNamingIt) {
  // a goal accepted while the robot comes up: the camera's mounting not known yet. The goal
  // waits (active, no end) up to max_wait from the detector's answer, then fails saying what
  GoalSession s;
  const auto id = s.begin(0.0);
  s.onReferenceStatus(id, true, "", 1.0);
  ASSERT_TRUE(s.active());
  EXPECT_TRUE(s.awaitPrerequisite(1.5, 4.0, "the camera's mounting", "no camera_info with a frame yet"));
  EXPECT_TRUE(s.awaitPrerequisite(4.9, 4.0, "the camera's mounting", "no camera_info with a frame yet"));
  EXPECT_FALSE(s.cycle(4.9).ended);
  EXPECT_FALSE(s.awaitPrerequisite(5.1, 4.0, "the camera's mounting", "no camera_info with a frame yet"));
  const auto c = s.cycle(5.1);
  ASSERT_TRUE(c.ended);
  EXPECT_EQ(c.ended->outcome, GoalOutcome::kFailed);
  EXPECT_EQ(c.ended->reason, "the camera's mounting is unknown after 4 s: no camera_info with a frame yet");
  // nothing to await without an active goal
  EXPECT_FALSE(s.awaitPrerequisite(6.0, 4.0, "the camera's mounting", ""));
  EXPECT_FALSE(s.cycle(6.0).ended);
}
