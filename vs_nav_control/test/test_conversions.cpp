// Messages <-> core types.
#include <gtest/gtest.h>

#include <set>

#include <tf2/LinearMath/Quaternion.h>

#include "conversions.h"

using namespace vs_nav_control;

TEST(Conversions, Odometry) {
  nav_msgs::Odometry m;
  m.header.stamp = ros::Time(12.5);
  m.pose.pose.position.x = 1.0;
  m.pose.pose.position.y = -2.0;
  tf2::Quaternion q;
  q.setRPY(0, 0, 0.7);
  m.pose.pose.orientation.x = q.x();
  m.pose.pose.orientation.y = q.y();
  m.pose.pose.orientation.z = q.z();
  m.pose.pose.orientation.w = q.w();
  m.twist.twist.linear.x = 0.3;
  m.twist.twist.angular.z = -0.2;
  const auto s = fromMsg(m);
  EXPECT_DOUBLE_EQ(s.stamp, 12.5);
  EXPECT_DOUBLE_EQ(s.pose.x, 1.0);
  EXPECT_NEAR(s.pose.theta, 0.7, 1e-9);
  EXPECT_DOUBLE_EQ(s.v, 0.3);
  EXPECT_DOUBLE_EQ(s.w, -0.2);
}

TEST(Conversions, Target) {
  vs_nav_msgs::Target m;
  m.header.stamp = ros::Time(3.0);
  m.status = vs_nav_msgs::Target::ESTIMATED;
  for (int i = 0; i < 8; ++i) m.corners_normalized[i] = 0.1 * i;
  for (int i = 0; i < 9; ++i) m.H_N[i] = i;
  m.plane_known = true;
  m.plane_normal.z = 1.0;
  m.plane_distance = 2.5;
  auto t = fromMsg(m);
  EXPECT_EQ(t.status, TargetState::kEstimated);
  ASSERT_EQ(t.corners.size(), 4u);
  EXPECT_DOUBLE_EQ(t.corners[3].y(), 0.7);
  EXPECT_DOUBLE_EQ(t.H_N(1, 2), 5.0);  // row-major
  ASSERT_TRUE(t.plane);
  EXPECT_DOUBLE_EQ(t.plane->d, 2.5);
  m.status = vs_nav_msgs::Target::LOST;
  m.plane_known = false;
  t = fromMsg(m);
  EXPECT_TRUE(t.corners.empty());
  EXPECT_FALSE(t.plane);
}

TEST(Conversions, ObstaclesRebuildTheSameSpline) {
  vs_nav_msgs::ObstacleArray a;
  a.header.stamp = ros::Time(1.0);
  a.status = "ok";
  vs_nav_msgs::Obstacle o;
  const vs_nav_obstacles::Points knots{{1.0, -0.5}, {1.2, 0.0}, {1.1, 0.4}, {0.9, 0.6}};
  for (const auto& k : knots) {
    geometry_msgs::Point p;
    p.x = k.x();
    p.y = k.y();
    o.knots.push_back(p);
    o.points.push_back(p);
  }
  a.obstacles.push_back(o);
  std::string why;
  const auto obs = fromMsg(a, &why);
  EXPECT_TRUE(why.empty());
  ASSERT_EQ(obs.obstacles.size(), 1u);
  const auto ref = vs_nav_obstacles::BSpline::interpolate(knots);
  for (double t : {0.0, 0.7, 1.5, 2.9}) EXPECT_NEAR((obs.obstacles[0].spline.point(t) - ref.point(t)).norm(), 0.0, 1e-12);
  a.status = "scan with 0 beams";
  fromMsg(a, &why);
  EXPECT_NE(why.find("0 beams"), std::string::npos);
}

TEST(Conversions, StateAndMarkers) {
  NavigatorOutput o;
  o.stamp = 4.0;
  o.behaviour = Behaviour::kCollisionAvoidance;
  o.controller = "blend";
  o.lambda = 0.4;
  o.command = Command{0.2, -0.1};
  o.escape = true;
  o.goal_pose = Pose2D{-1.0, 0.2, 0.1};
  o.predicted = {Pose2D{0, 0, 0}, Pose2D{0.1, 0, 0}, Pose2D{0.2, 0, 0}};
  o.collision_predicted = true;
  ObstacleModel m;
  m.spline = vs_nav_obstacles::BSpline::interpolate(vs_nav_obstacles::Points{{1, -1}, {1, 1}});
  o.followed = m;
  const auto s = toStateMsg(o, "GOAL_DRIVEN -> COLLISION_AVOIDANCE: collision predicted", 3.5, 12.0);
  EXPECT_EQ(s.behaviour, "COLLISION_AVOIDANCE");
  EXPECT_DOUBLE_EQ(s.lambda, 0.4);
  EXPECT_DOUBLE_EQ(s.cmd.angular.z, -0.1);
  EXPECT_TRUE(s.goal_pose_known);
  EXPECT_DOUBLE_EQ(s.goal_pose.x, -1.0);
  const auto a = toMarkers(o, ros::Time(4.0), MarkerStyle{});
  std::set<std::string> ns;
  for (const auto& mk : a.markers) ns.insert(mk.ns);
  for (const char* n : {"xi0", "xi_plus", "predicted", "decision", "goal"}) EXPECT_TRUE(ns.count(n)) << n;
}
