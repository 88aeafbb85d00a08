// GOAL_DRIVEN and COLLISION_AVOIDANCE (thesis §3.5.3-§3.5.4): the goal-driven motion (the
// servo, the positioning close to the goal, the virtual line without a target), predicted
// for the collision check and blended with the avoidance by the supervisor.
#include <algorithm>
#include <cmath>
#include <memory>

#include "format.h"
#include "vs_nav_control/navigator.h"
#include "vs_nav_control/reacquisition.h"
#include "vs_nav_obstacles/pose2d.h"

namespace vs_nav_control {

using vs_nav_obstacles::between;
using vs_nav_obstacles::compose;

Command Navigator::stepGoalDriven(double now, const Pose2D& robot, double dt, NavigatorOutput& out) {
  // positioning may go on blind, on odometry from where vision last put the goal
  const bool on_odometry = positioning_active_ && goal_pose_ && now - last_seen_ <= p_.positioning_blind_time;
  if (!haveCorners() && !on_odometry) {
    if (!target_point_) transition(now, Behaviour::kSearch, "target lost, no estimate", out);
    else if (!estimatePlausible()) transition(now, Behaviour::kSearch, "target lost, " + doubtText(), out);
    else transition(now, Behaviour::kTargetReacquisition, "target lost", out);
    return Command{};
  }
  if (!visible() && !on_odometry && now - last_seen_ > p_.estimation_grace) {
    const std::string why = "poster out of view for " + fmt(now - last_seen_, 1) + " s";
    if (estimatePlausible()) transition(now, Behaviour::kTargetReacquisition, why, out);
    else transition(now, Behaviour::kSearch, why + ", " + doubtText(), out);
    return Command{};
  }
  return driveToGoal(now, robot, dt, false, out);
}

Command Navigator::stepAvoidance(double now, const Pose2D& robot, double dt, NavigatorOutput& out) {
  if (now - entered_ > p_.max_avoidance_time) {
    transition(now, Behaviour::kFailed, "avoidance longer than " + fmt(p_.max_avoidance_time, 0) + " s", out);
    return Command{};
  }
  return driveToGoal(now, robot, dt, true, out);
}

Command Navigator::driveToGoal(double now, const Pose2D& robot, double dt, bool avoiding, NavigatorOutput& out) {
  takeOverPositioning(now, robot, out);
  auto m = goalMotion(now, robot, avoiding, out);
  if (!m) return Command{};
  // positioning on odometry goes on blind: its own roll-out is the one to check
  if (!visible() && target_point_ && !(positioning_active_ && goal_pose_)) predictOutOfView(robot, avoiding, *m);
  const GoalMotion base = *m;
  throughPassage(robot, avoiding, *m, out);
  if (passage_) {
    // the convex-chain models of two door edges are ambiguous (their splines bend into the
    // gap): the passage's own roll-out is checked against the laser's points instead, and
    // while it is clear no avoidance starts (the emergency stop still holds)
    const Command go = m->go;
    if (passageClear(robot)) {
      out.go = go;
      out.controller = "passage (" + fmt(100 * passage_->width(), 0) + " cm)";
      out.predicted.clear();
      return go;
    }
    passage_.reset();
    out.passage.reset();
    *m = base;
  }
  return supervise(now, robot, dt, *m, out);
}

void Navigator::takeOverPositioning(double now, const Pose2D& robot, NavigatorOutput& out) {
  if (positioning_active_ || p_.positioning == PositioningScheme::kNone || !goal_pose_ ||
      !(std::hypot(goal_pose_->x, goal_pose_->y) < p_.positioning_distance))
    return;
  // the manoeuvre must be clear of what the laser has seen (checked twice a second)
  bool go_ahead = std::hypot(goal_pose_->x, goal_pose_->y) < p_.positioning_force_distance;
  if (!go_ahead && now - positioning_checked_ >= 0.5) {
    positioning_checked_ = now;
    go_ahead = positioningClear(robot, *goal_pose_);
  }
  if (go_ahead) {
    positioning_active_ = true;
    positioning_.reset();
  } else {
    out.positioning_blocked = true;
  }
}

bool Navigator::positioningClear(const Pose2D& robot, const Pose2D& goal_pose) const {
  if (!(p_.positioning_check_time > 0)) return true;
  // the points the manoeuvre can reach: it stays about as far from the goal as the robot is
  const Pose2D goal = compose(robot, vs_nav_obstacles::inverse(goal_pose));
  const double reach = std::hypot(goal_pose.x, goal_pose.y) + 2 * p_.positioning_params.max_backup_distance +
                       p_.avoidance.robot_radius + p_.avoidance.margin;
  const vs_nav_obstacles::Points near = memory_.within(Vec2(goal.x, goal.y), reach);
  if (near.empty()) return true;
  PositioningController pc(p_.positioning, p_.positioning_params);
  const auto pred = vs_nav_obstacles::predictCollision(
      {near}, robot,
      [&](const Pose2D& q, double, double& v, double& w) {
        bool done = false;
        const Command c = pc.compute(compose(goal_pose, between(robot, q)), done);
        v = c.v;
        w = c.w;
      },
      p_.positioning_check_time, p_.avoidance.dt, p_.avoidance.robot_radius + p_.avoidance.margin);
  return !pred.collides;
}

std::optional<Navigator::GoalMotion> Navigator::goalMotion(double now, const Pose2D& robot, bool avoiding,
                                                           NavigatorOutput& out) {
  GoalMotion m;
  m.on_target = (haveCorners() && servo_) || (positioning_active_ && goal_pose_);
  if (!m.on_target && leg_) {
    // a route's poster not seen yet: towards where the leg ends
    const OdometricLegParams lp = p_.leg;
    const Pose2D end = *leg_;
    m.go = legCommand(robot, end, lp);
    m.predict = [end, lp](const Pose2D& q, double) { return legCommand(q, end, lp); };
    return m;
  }
  if (!m.on_target) {
    // no target to servo on: the virtual straight line of §3.5.5.3
    const Pose2D line = supervisor_.lineOrigin();
    const auto& ap = p_.avoidance.avoidance;
    auto lineCommand = [line, ap](const Pose2D& q) {
      return Command{ap.v, std::clamp(virtualLineOmega(line, q, ap.v, ap.k_virtual), -ap.w_max, ap.w_max)};
    };
    m.go = lineCommand(robot);
    m.predict = [lineCommand](const Pose2D& q, double) { return lineCommand(q); };
    return m;
  }
  double fe = -1;
  if (positioning_active_ && goal_pose_) {
    const auto c = positioningCommand(now, avoiding, out);
    if (!c) return std::nullopt;
    m.go = *c;
  }
  // a refused ending stops the positioning: the servo goes on from the image
  if (!(positioning_active_ && goal_pose_)) m.go = goalCommand(Pose2D{}, nullptr, &fe);
  if (servo_ && haveCorners()) {
    const VisualState s = visualState(Pose2D{});
    fe = servo_->error(s);
  }
  out.feature_error = fe;
  if (!avoiding && p_.positioning == PositioningScheme::kNone && visible() && fe >= 0 && fe < p_.feature_tolerance) {
    transition(now, Behaviour::kGoalReached, "feature error " + fmt(fe, 4) + " below tolerance", out);
    return std::nullopt;
  }
  // the roll-outs run a copy of the positioning: its steps are not the robot's
  auto pc = std::make_shared<PositioningController>(positioning_);
  m.predict = [this, robot, pc](const Pose2D& q, double) { return goalCommand(between(robot, q), pc.get(), nullptr); };
  return m;
}

std::optional<Command> Navigator::positioningCommand(double now, bool avoiding, NavigatorOutput& out) {
  bool done = false;
  const HeadingWindow view =
      visible() ? viewWindow(target_->corners, goal_pose_->theta, p_.half_fov, p_.view_margin) : HeadingWindow{};
  const Command go = positioning_.compute(*goal_pose_, done, view);
  out.positioning_step = positioning_.step();
  if (!done) stopped_at_ = -1.0;
  if (!avoiding && done) {
    const Pose2D at = *goal_pose_;
    if (confirmGoal(now, fmt(100 * std::hypot(at.x, at.y), 1) + " cm, " + fmt(at.theta * 180 / M_PI, 2) + " deg", out))
      return std::nullopt;
  }
  if (positioning_.failed()) {
    transition(now, Behaviour::kFailed, "positioning: arrived beside the goal too often", out);
    return std::nullopt;
  }
  return go;
}

void Navigator::predictOutOfView(const Pose2D& robot, bool avoiding, GoalMotion& m) const {
  // out of view, what will follow the avoidance is re-acquisition (a turn in place towards
  // the target) and then the approach: predict that, not the servo on an estimate the
  // robot will not keep
  if (anchor_ && servo_) {
    // the approach is the servo on the corners from there, towards the goal: not a
    // straight line to the poster (ending an avoidance on that prediction let the servo's
    // curve back to the goal's axis run into the obstacle just passed). While avoiding,
    // the goal-driven command is that approach too: the one the roll-outs predict (the
    // servo on corners far out of the view drove the robot into a second obstacle no
    // roll-out saw, at the emergency stop for good)
    m.predict = [this](const Pose2D& q, double) { return approachCommand(q); };
    if (avoiding) m.go = approachCommand(robot);
  } else {
    const Vec2 tp = target_point_->head<2>();
    const double lh = p_.lambda_h, thr = std::atan(p_.thr_hc), v_go = p_.servo.v_max;
    m.predict = [tp, lh, thr, v_go](const Pose2D& q, double) {
      const double e = wrapAngle(std::atan2(tp.y() - q.y, tp.x() - q.x) - q.theta);
      return std::abs(e) > thr ? Command{0.0, lh * e} : Command{v_go, lh * e};
    };
  }
}

Command Navigator::supervise(double now, const Pose2D& robot, double dt, const GoalMotion& m, NavigatorOutput& out) {
  // what the latest scan does not already hold, within the predictions' reach
  const vs_nav_obstacles::Points remembered =
      memory_.within(Vec2(robot.x, robot.y), predictionReach(p_.avoidance), obstacles_stamp_);
  const SupervisorOutput s =
      supervisor_.update(obstacles_, robot, m.go, m.predict, visible(), targetBearing(robot), dt, &remembered);
  out.go = s.go;
  out.co = s.co;
  out.lambda = s.lambda;
  out.avoidance_active = s.active;
  out.escape = s.escape;
  out.clockwise = s.clockwise;
  out.virtual_used = s.virtual_used;
  out.avoidance_obstacle = s.active ? s.obstacle_id : -1;
  out.avoidance_episodes = s.active ? s.obstacle_episodes : 0;
  out.end_blocked = s.end_blocked;
  out.model_free = s.model_free;
  if (s.model_free_started) out.model_free_cause = s.cause;
  out.w_virtual = s.w_virtual;
  out.errors = s.errors;
  out.collision_predicted = s.prediction.collides;
  out.collision_time = s.prediction.collides ? s.prediction.time : -1.0;
  out.predicted = s.predicted;
  if (s.active || s.ended || s.lambda > 0) out.followed = supervisor_.followed();
  if (s.model_free)
    out.controller = "avoidance (model-free)";
  else if (s.active || s.lambda > 0)
    out.controller = s.lambda >= 1.0 ? "avoidance" : (s.lambda > 0 ? "blend" : "goal (avoidance armed)");
  else
    out.controller = positioning_active_ ? std::string("positioning:") + toString(p_.positioning)
                                         : std::string("ibvs:") + toString(p_.servo.law) +
                                               (out.positioning_blocked ? " (positioning not clear)" : "");
  if (!m.on_target && !s.active) out.controller = leg_ ? "odometric leg" : "virtual line";
  if (s.started || s.handed_over) {
    transition(now, Behaviour::kCollisionAvoidance, s.cause, out);
  } else if (s.ended) {
    if (visible()) transition(now, Behaviour::kGoalDriven, s.cause + ", poster in view", out);
    else if (leg_) transition(now, Behaviour::kOdometricLeg, s.cause + ", back on the odometric leg", out);
    else if (!(haveCorners() || target_point_))
      transition(now, Behaviour::kSearch, s.cause + ", no estimate of the poster", out);
    else if (!estimatePlausible())
      transition(now, Behaviour::kSearch, s.cause + ", poster out of view, " + doubtText(), out);
    else transition(now, Behaviour::kTargetReacquisition, s.cause + ", poster out of view", out);
  }
  return s.command;
}

Command Navigator::goalCommand(const Pose2D& delta, PositioningController* pc, double* feature_error) const {
  if (pc && positioning_active_ && goal_pose_) {
    bool done = false;
    return pc->compute(compose(*goal_pose_, delta), done);
  }
  if (!servo_ || !haveCorners()) return Command{};
  const VisualState s = visualState(delta);
  if (s.x.empty()) return Command{};
  if (feature_error) *feature_error = servo_->error(s);
  return servo_->compute(s);
}

Command Navigator::approachCommand(const Pose2D& q) const {
  if (!anchor_ || !servo_) return Command{};
  const VisualState s = visualStateFrom(anchor_->target, between(anchor_->robot, q));
  if (s.x.empty()) {
    // behind the camera there: turning towards where it is believed to be
    if (!target_point_) return Command{};
    return Command{0.0, p_.lambda_h * wrapAngle(targetBearing(q) - q.theta)};
  }
  if (std::abs(massCentreX(s.x)) >= p_.thr_hc) return Command{0.0, reacquisitionOmega(s.x, p_.lambda_h)};  // (3.27)
  return servo_->compute(s);
}

}  // namespace vs_nav_control
