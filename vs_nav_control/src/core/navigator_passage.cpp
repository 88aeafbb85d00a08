// Through a passage (passage.h): where the goal-driven way crosses a door too narrow for the
// envelope avoidance, its centre line is followed instead until the robot is through.
#include <cmath>

#include "vs_nav_control/navigator.h"
#include "vs_nav_obstacles/collision.h"

namespace vs_nav_control {

void Navigator::throughPassage(const Pose2D& robot, bool avoiding, GoalMotion& m, NavigatorOutput& out) {
  if (avoiding || positioning_active_ || !p_.passage.enabled) {
    passage_.reset();
    return;
  }
  const Vec2 at(robot.x, robot.y);
  if (passage_ && (passed(robot, *passage_, p_.passage) || (passage_->centre() - at).norm() > p_.passage.look_ahead + 1.0))
    passage_.reset();
  // a passage is looked for once per scan: the robot moves a few cm between two
  if (!passage_ && passage_searched_ != obstacles_stamp_) {
    // where the way goes: the leg's end, the poster, the goal; else straight on
    Vec2 towards = at + 3.0 * Vec2(std::cos(robot.theta), std::sin(robot.theta));
    if (leg_) towards = Vec2(leg_->x, leg_->y);
    else if (target_point_) towards = target_point_->head<2>();
    else if (goal_odom_) towards = Vec2(goal_odom_->x, goal_odom_->y);
    // the latest scan only: the remembered points drift with the odometry, and a door's
    // edges seen twice a few cm apart narrow it below min_width (the laser's 240 deg still
    // sees the edges beside the robot in the door)
    passage_ = findPassage(scan_points_, at, towards, p_.passage);
    if (!passage_) passage_searched_ = obstacles_stamp_;
  }
  if (!passage_) return;
  const Passage s = *passage_;
  const PassageParams pp = p_.passage;
  m.go = passageCommand(robot, s, pp);
  m.predict = [s, pp](const Pose2D& q, double) { return passageCommand(q, s, pp); };
  out.passage = s;
}

bool Navigator::passageClear(const Pose2D& robot) const {
  const PassageParams pp = p_.passage;
  const Passage s = *passage_;
  const Vec2 at(robot.x, robot.y);
  // through and beyond it, at its speed
  const double horizon = ((s.centre() - at).norm() + pp.beyond + pp.lead) / pp.speed;
  // the latest scan's points (as findPassage's); the emergency stop keeps the memory
  const auto pred = vs_nav_obstacles::predictCollision(
      {scan_points_}, robot,
      [&](const Pose2D& q, double, double& v, double& w) {
        const Command c = passageCommand(q, s, pp);
        v = c.v;
        w = c.w;
      },
      horizon, p_.avoidance.dt, p_.safety.robot_radius + pp.clearance);
  return !pred.collides;
}

}  // namespace vs_nav_control
