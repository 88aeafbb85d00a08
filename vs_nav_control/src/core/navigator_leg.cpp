// ODOMETRIC_LEG (ours): a route's next waypoint by odometry, and the hand-over from one
// waypoint's navigator to the next.
#include <cmath>

#include "format.h"
#include "vs_nav_control/navigator.h"
#include "vs_nav_obstacles/pose2d.h"

namespace vs_nav_control {

using vs_nav_obstacles::compose;

void Navigator::startLeg(const Pose2D& from_robot) {
  leg_pending_ = from_robot;
  leg_.reset();
  leg_arrived_ = false;
  leg_started_ = -1.0;
  behaviour_ = Behaviour::kOdometricLeg;
}

std::unique_ptr<Navigator> Navigator::handOver(const NavigatorParams& p, const std::optional<Pose2D>& from_previous) const {
  auto n = std::make_unique<Navigator>(p);
  n->odom_ = odom_;
  n->continuity_ = continuity_;  // an odometry reset's bridge goes on
  n->obstacles_ = obstacles_;
  n->scan_points_ = scan_points_;
  n->obstacles_stamp_ = obstacles_stamp_;
  n->memory_ = memory_;
  n->last_command_ = last_command_;
  n->last_update_ = last_update_;
  n->recovery_side_ = recovery_side_;
  n->setHalfFov(p_.half_fov);  // the camera_info's, when it came
  // the camera is alive; the next poster is not seen yet (until the tracker has its reference)
  if (target_) {
    TargetObservation lost;
    lost.stamp = target_->stamp;
    lost.status = TargetState::kLost;
    n->target_ = lost;
    n->target_received_ = target_received_;
  }
  if (from_previous) {
    const Pose2D robot = odom_.empty() ? Pose2D{} : odom_.newest().value.pose;
    const Pose2D base = goal_odom_.value_or(robot);
    n->leg_ = compose(base, *from_previous);
    n->behaviour_ = Behaviour::kOdometricLeg;
  }
  return n;
}

Command Navigator::stepOdometricLeg(double now, const Pose2D& robot, double dt, NavigatorOutput& out) {
  out.controller = "odometric leg";
  if (visible()) {
    transition(now, Behaviour::kGoalDriven, "poster detected on the odometric leg", out);
    return Command{};
  }
  if (!leg_) {  // the leg was placed from a pose the robot never reported (cannot last: odometry is fresh here)
    transition(now, Behaviour::kObjectRecognition, "no odometric leg to drive", out);
    return Command{};
  }
  if (now - leg_started_ > p_.leg.max_time) {
    transition(now, Behaviour::kFailed,
               "the odometric leg took longer than " + fmt(p_.leg.max_time, 0) + " s without seeing the poster", out);
    return Command{};
  }
  const double d = std::hypot(leg_->x - robot.x, leg_->y - robot.y);
  if (!leg_arrived_ && d > p_.leg.position_tolerance) return driveToGoal(now, robot, dt, false, out);
  leg_arrived_ = true;
  const double e = wrapAngle(leg_->theta - robot.theta);
  if (std::abs(e) > p_.leg.heading_tolerance) {
    out.controller = "odometric leg (turning to the waypoint's heading)";
    return legAlignCommand(robot, *leg_, p_.leg);
  }
  transition(now, Behaviour::kObjectRecognition,
             "odometric leg ended (by odometry) without a detection: looking along the waypoint's heading", out);
  return Command{};
}

}  // namespace vs_nav_control
