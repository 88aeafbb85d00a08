#include "vs_nav_control/navigator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "format.h"
#include "vs_nav_obstacles/pose2d.h"

namespace vs_nav_control {
namespace {

bool finite(const Mat3& m) { return m.allFinite(); }
bool finite(const Vec2& v) { return v.allFinite(); }

using vs_nav_obstacles::between;
using vs_nav_obstacles::compose;
using vs_nav_obstacles::transformPoint;

}  // namespace


const char* toString(Behaviour b) {
  switch (b) {
    case Behaviour::kObjectRecognition: return "OBJECT_RECOGNITION";
    case Behaviour::kGoalDriven: return "GOAL_DRIVEN";
    case Behaviour::kCollisionAvoidance: return "COLLISION_AVOIDANCE";
    case Behaviour::kTargetReacquisition: return "TARGET_REACQUISITION";
    case Behaviour::kSearch: return "SEARCH";
    case Behaviour::kGoalReached: return "GOAL_REACHED";
    case Behaviour::kFailed: return "FAILED";
    case Behaviour::kOdometricLeg: return "ODOMETRIC_LEG";
  }
  return "?";
}

std::string validate(const NavigatorParams& p) {
  std::ostringstream os;
  os << validate(p.servo) << validate(p.positioning_params) << validate(p.avoidance) << validate(p.safety);
  if (!(p.mount.height > 0)) os << "camera height must be > 0 m; ";
  if (!(p.positioning_distance > 0)) os << "positioning_distance must be > 0 m; ";
  if (!(p.positioning_check_time >= 0)) os << "positioning_check_time must be >= 0 s; ";
  if (!(p.positioning_force_distance >= 0 && p.positioning_force_distance <= p.positioning_distance))
    os << "positioning_force_distance must be in [0, positioning_distance] m; ";
  if (!(p.half_fov > 0 && p.half_fov < M_PI / 2)) os << "half_fov must be in (0, pi/2) rad; ";
  if (!(p.view_margin >= 0 && p.view_margin < p.half_fov)) os << "view_margin must be in [0, half_fov) rad; ";
  if (!(p.feature_tolerance > 0)) os << "feature_tolerance must be > 0; ";
  if (!(p.reached_feature_tolerance > 0)) os << "reached_feature_tolerance must be > 0 (normalized); ";
  if (!(p.reached_wait > 0)) os << "reached_wait must be > 0 s; ";
  if (!(p.reached_settle >= 0 && p.reached_settle < p.reached_wait))
    os << "reached_settle must be in [0, reached_wait) s; ";
  if (p.reached_max_refusals < 0) os << "reached_max_refusals must be >= 0; ";
  if (!(p.reacquisition_max_sigma > 0)) os << "reacquisition_max_sigma must be > 0 rad; ";
  if (!(p.lambda_h > 0)) os << "lambda_h must be > 0 1/s; ";
  if (!(p.thr_hc > 0 && p.thr_hc < 1)) os << "thr_hc must be in (0, 1) (normalized image units); ";
  if (!(p.recognition_timeout > 0)) os << "recognition_timeout must be > 0 s; ";
  if (!(p.estimation_grace >= 0)) os << "estimation_grace must be >= 0 s; ";
  if (!(p.positioning_blind_time >= 0)) os << "positioning_blind_time must be >= 0 s; ";
  if (!(p.reacquisition_timeout > 0)) os << "reacquisition_timeout must be > 0 s; ";
  os << validate(p.search) << validate(p.leg) << validate(p.passage);
  if (!(p.search.step < 2 * p.half_fov)) os << "search_step must be < 2 half_fov rad (headings between pauses unseen); ";
  if (!(p.max_avoidance_time > 0) || p.max_avoidances < 1 || !(p.max_mission_time > 0))
    os << "max_avoidance_time, max_avoidances and max_mission_time must be > 0; ";
  if (!(p.odom_timeout > 0) || !(p.laser_timeout > 0) || !(p.camera_timeout > 0) || !(p.max_missing_time > 0))
    os << "input timeouts must be > 0 s; ";
  if (p.avoidance.avoidance.v > p.safety.v_max) os << "avoidance v exceeds safety v_max; ";
  if (!(p.obstacle_memory >= 0) || !(p.memory_cell > 0)) os << "obstacle_memory must be >= 0 s and memory_cell > 0 m; ";
  if (!(p.recovery_turn >= 0 && p.recovery_turn <= p.safety.w_max)) os << "recovery_turn must be in [0, safety w_max] rad/s; ";
  return os.str();
}

Navigator::Navigator(const NavigatorParams& p)
    : p_(p),
      memory_(p.obstacle_memory, p.memory_cell),
      visual_prediction_(p.mount, p.servo.z_bar),
      positioning_(p.positioning, p.positioning_params),
      supervisor_(p.avoidance),
      search_(p.search) {
  const auto err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("bad navigator parameters: " + err);
}


bool Navigator::setHalfFov(double rad) {
  if (!(rad > p_.view_margin && rad < M_PI / 2)) return false;
  p_.half_fov = rad;
  return true;
}

// ---- inputs ---------------------------------------------------------------------------

std::string Navigator::onOdometry(const OdometrySample& s) {
  std::string why;
  if (!std::isfinite(s.stamp) || !std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) || !std::isfinite(s.pose.theta) ||
      !std::isfinite(s.v) || !std::isfinite(s.w))
    why = "odometry with non-finite values";
  else if (!odom_.empty() && s.stamp < odom_.newest().stamp)
    why = "odometry stamp went backwards (" + fmt(s.stamp, 3) + " < " + fmt(odom_.newest().stamp, 3) + ")";
  if (!why.empty()) return rejected_ = why;
  OdometrySample c = s;
  c.pose = continuity_.bridge(s.stamp, s.pose, s.v, s.w, &notice_);
  if (!odom_.empty() && s.stamp == odom_.newest().stamp) odom_.replaceNewest(c);  // the same instant: the newer word
  else odom_.add(s.stamp, c);
  return "";
}

std::string Navigator::onTarget(const TargetObservation& t) {
  std::string why;
  const bool with_corners = t.status == TargetState::kTracking || t.status == TargetState::kEstimated;
  if (!std::isfinite(t.stamp)) why = "target with a non-finite stamp";
  else if (with_corners && t.corners.size() != 4) why = "target TRACKING/ESTIMATED without 4 corners";
  else if (!finite(t.H_N)) why = "target with a non-finite homography";
  else if (target_ && t.stamp < target_->stamp) why = "target stamp went backwards";
  for (const auto& c : t.corners)
    if (why.empty() && !finite(c)) why = "target with non-finite corners";
  if (!why.empty()) return rejected_ = why;
  target_ = t;
  // a plane that is not one (non-finite, no normal, behind the camera) is dropped, the
  // target kept: the laws fall back on the uniform depth
  if (t.plane) {
    const double nn = t.plane->n.norm();
    if (!t.plane->n.allFinite() || !std::isfinite(t.plane->d) || !(t.plane->d > 0) || !(nn > 0.5 && nn < 2.0)) {
      target_->plane.reset();
      rejected_ = "target plane dropped (needs a normal and d > 0)";
    } else {
      target_->plane->n /= nn;
    }
  }
  if (!with_corners) target_->corners.clear();
  target_received_ = t.stamp;
  return "";
}

std::string Navigator::onObstacles(const ObstacleObservation& o) {
  if (!std::isfinite(o.stamp)) return rejected_ = "obstacles with a non-finite stamp";
  if (!o.sensor_origin.allFinite()) return rejected_ = "obstacles with a non-finite sensor origin";
  for (const auto& m : o.obstacles) {
    for (const auto& q : m.points)
      if (!finite(q)) return rejected_ = "obstacle with non-finite points";
    for (const auto& q : m.spline.vertices())
      if (!finite(q)) return rejected_ = "obstacle with a non-finite spline";
  }
  const auto pose = poseAt(o.stamp);
  if (!pose) return rejected_ = "no odometry at the scan's stamp " + fmt(o.stamp, 3);
  obstacles_.clear();
  for (const auto& m : o.obstacles) {
    if (m.points.empty()) continue;
    ObstacleModel w;
    w.points.reserve(m.points.size());
    for (const auto& q : m.points) w.points.push_back(transformPoint(*pose, q));
    vs_nav_obstacles::Points knots;
    for (const auto& q : m.spline.vertices()) knots.push_back(transformPoint(*pose, q));
    // interpolation commutes with rigid motions: the same curve, in odom
    w.spline = knots.empty() ? vs_nav_obstacles::BSpline::interpolate(w.points) : vs_nav_obstacles::BSpline::interpolate(knots);
    obstacles_.push_back(std::move(w));
  }
  obstacles_stamp_ = o.stamp;
  scan_points_.clear();
  for (const auto& m : obstacles_) scan_points_.insert(scan_points_.end(), m.points.begin(), m.points.end());
  // the memory: what the laser has seen lately, for what it cannot see now
  memory_.add(scan_points_, o.stamp, transformPoint(*pose, o.sensor_origin));
  return "";
}

std::optional<Pose2D> Navigator::poseAt(double t) const {
  const auto [before, after] = odom_.around(t);
  if (!before) {  // before the first: its pose within a millisecond
    if (after && t >= after->stamp - 1e-3) return after->value.pose;
    return std::nullopt;
  }
  const OdometrySample& a = before->value;
  if (!after) {  // after the newest: moved on with its own twist for up to 0.5 s
    const double dt = t - before->stamp;
    if (dt > 0.5) return std::nullopt;
    return vs_nav_common::unicycleStep(a.pose, a.v, a.w, dt);
  }
  return vs_nav_common::interpolate(a.pose, after->value.pose, vs_nav_common::fractionBetween(*before, *after, t));
}

bool Navigator::haveCorners() const { return target_ && target_->corners.size() == 4; }
bool Navigator::visible() const { return target_ && target_->status == TargetState::kTracking; }

void Navigator::transition(double now, Behaviour to, const std::string& cause, NavigatorOutput& out) {
  Transition t{now, behaviour_, to, cause};
  transitions_.push_back(t);
  out.transition = t;
  if (behaviour_ == Behaviour::kCollisionAvoidance && to != Behaviour::kCollisionAvoidance) supervisor_.reset();
  behaviour_ = to;
  entered_ = now;
  if (to == Behaviour::kGoalDriven) {
    positioning_active_ = false;
    positioning_.reset();
    reached_waiting_since_ = -1.0;
    stopped_at_ = -1.0;
  }
  if (to == Behaviour::kSearch) {
    // turning first towards where the poster was last believed to be
    const double e = target_point_ ? wrapAngle(targetBearing(out.robot) - out.robot.theta) : 1.0;
    search_.start(now, out.robot.theta, e >= 0 ? 1.0 : -1.0);
  }
  if (to == Behaviour::kFailed) failure_ = cause;
}

// ---- the cycle --------------------------------------------------------------------------

std::string Navigator::missingInputs(double now) const {
  std::string missing;
  auto add = [&](const char* what) { missing += (missing.empty() ? "" : ", ") + std::string(what); };
  if (odom_.empty() || now - odom_.newest().stamp > p_.odom_timeout) add("odometry");
  if (now - obstacles_stamp_ > p_.laser_timeout) add("laser");
  if (!target_ || now - target_received_ > p_.camera_timeout) add("camera");
  return missing;
}

void Navigator::locateTarget(const Pose2D& robot, bool camera_fresh, NavigatorOutput& out) {
  // where the robot was when the target's image was taken
  const Pose2D seen_from = target_ ? poseAt(target_->stamp).value_or(robot) : robot;
  if (target_ && camera_fresh) {
    if (visible()) {
      last_seen_ = target_->stamp;
      leg_.reset();  // the poster seen: vision takes over from the leg for good
      if (!servo_) {
        // s*: the reference image's corners, H_N⁻¹ x (the tracker's H_N maps reference to current)
        DesiredFeatures d;
        const Mat3 Hi = target_->H_N.inverse();
        for (const auto& q : target_->corners) {
          const Vec3 r = Hi * Vec3(q.x(), q.y(), 1.0);
          d.x.emplace_back(r.x() / r.z(), r.y() / r.z());
        }
        servo_ = std::make_unique<GoalDrivenController>(d, p_.mount, p_.servo);
      }
      out.image_scale = servo_->imageScale(target_->corners);
    }
    if (haveCorners()) {
      rememberTarget(seen_from);
      anchor_ = ViewAnchor{seen_from, *target_};
    }
  }
  goal_pose_.reset();
  std::optional<Pose2D> seen;
  // a poster never tracked is not placed from the tracker's estimate (a route's next poster,
  // detected once and not tracked: a wrong homography put its goal behind the robot and the
  // blind positioning drove there)
  const bool tracked_once = last_seen_ > -1e8;
  if (haveCorners() && target_->plane && tracked_once) seen = poseFromHomography(target_->H_N, *target_->plane, p_.mount);
  // the image is of the robot where it was at the image's stamp: the goal goes into odom
  // from there (a turn during the image's latency is not a heading error), and odometry
  // carries it to now — and on while the poster cannot be projected
  if (seen) goal_odom_ = compose(seen_from, vs_nav_obstacles::inverse(*seen));
  if (goal_odom_ && (seen || positioning_active_)) goal_pose_ = between(*goal_odom_, robot);
  out.goal_pose = goal_pose_;
  if (target_point_) out.target_point = target_point_->head<2>();
  out.leg_end = leg_;
}

NavigatorOutput Navigator::update(double now) {
  NavigatorOutput out;
  out.stamp = now;
  if (!std::isfinite(now)) now = last_update_ >= 0 ? last_update_ : 0.0;
  if (started_ < 0) started_ = entered_ = now;
  const double dt = last_update_ < 0 ? 0.0 : std::clamp(now - last_update_, 0.0, 1.0);
  last_update_ = now;

  const std::string missing = missingInputs(now);
  out.missing = missing;
  out.rejected = rejected_;
  out.notice = notice_;
  notice_.clear();
  const Pose2D robot = odom_.empty() ? Pose2D{} : poseAt(now).value_or(odom_.newest().value.pose);
  out.robot = robot;
  if (leg_pending_ && !odom_.empty()) {
    leg_ = compose(robot, *leg_pending_);
    leg_pending_.reset();
  }
  if (leg_ && leg_started_ < 0) leg_started_ = now;
  locateTarget(robot, missing.find("camera") == std::string::npos, out);

  Command cmd;
  const bool terminal = behaviour_ == Behaviour::kGoalReached || behaviour_ == Behaviour::kFailed;
  if (terminal) {
    out.controller = "stop";
  } else if (!missing.empty()) {
    // stale or missing input: stop, say which; the behaviour's clock does not run
    if (missing_since_ < 0) missing_since_ = now;
    entered_ += dt;
    out.controller = "stop (missing input)";
    if (now - missing_since_ > p_.max_missing_time)
      transition(now, Behaviour::kFailed, missing + " missing for " + fmt(now - missing_since_, 1) + " s", out);
  } else {
    missing_since_ = -1.0;
    if (now - started_ > p_.max_mission_time) {
      transition(now, Behaviour::kFailed, "mission longer than " + fmt(p_.max_mission_time, 0) + " s", out);
    } else if (supervisor_.episodes() > p_.max_avoidances) {
      transition(now, Behaviour::kFailed, "more than " + std::to_string(p_.max_avoidances) + " avoidances", out);
    } else {
      switch (behaviour_) {
        case Behaviour::kObjectRecognition: cmd = stepObjectRecognition(now, out); break;
        case Behaviour::kGoalDriven: cmd = stepGoalDriven(now, robot, dt, out); break;
        case Behaviour::kCollisionAvoidance: cmd = stepAvoidance(now, robot, dt, out); break;
        case Behaviour::kTargetReacquisition: cmd = stepTargetReacquisition(now, robot, out); break;
        case Behaviour::kSearch: cmd = stepSearch(now, robot, out); break;
        case Behaviour::kOdometricLeg: cmd = stepOdometricLeg(now, robot, dt, out); break;
        case Behaviour::kGoalReached:
        case Behaviour::kFailed: break;
      }
    }
  }
  if (behaviour_ == Behaviour::kGoalReached || behaviour_ == Behaviour::kFailed || !missing.empty()) cmd = Command{};
  // looking for the poster: the detector on every frame (the tracker asks at its own rate
  // otherwise, lower while its estimate says the poster is out of view)
  if (!visible() && (behaviour_ == Behaviour::kObjectRecognition || behaviour_ == Behaviour::kTargetReacquisition ||
                     behaviour_ == Behaviour::kSearch || behaviour_ == Behaviour::kOdometricLeg ||
                     (behaviour_ == Behaviour::kCollisionAvoidance && leg_)))
    out.request_detection = true;

  out.command = safeCommand(cmd, robot, dt, out);
  out.behaviour = behaviour_;
  out.failure = failure_;
  return out;
}

Command Navigator::safeCommand(Command cmd, const Pose2D& robot, double dt, NavigatorOutput& out) {
  if (!cmd.finite()) cmd = Command{};
  if (std::abs(cmd.v) > 0 || std::abs(cmd.w) > 0) {
    const double reach = p_.safety.robot_radius + p_.safety.stop_margin + p_.safety.v_max * p_.safety.stop_time + 0.1;
    const std::vector<Vec2> near = memory_.aroundRobot(robot, reach);
    if (emergencyStop(near, cmd, p_.safety)) {
      // stop; turning in place moves nothing (a round robot), so the turn is kept and the
      // controllers can turn away from what blocks the way
      out.emergency_stop = true;
      // a turn away from the nearest point: the controllers' own if it is, and strong enough
      // (turning towards it never clears the way); the side kept while the stop lasts (a
      // point straight ahead changes sides as the robot turns)
      double best = 1e18, side = 1.0;
      for (const auto& q : near)
        if (q.squaredNorm() < best) best = q.squaredNorm(), side = q.y() >= 0 ? -1.0 : 1.0;
      if (recovery_side_ != 0) side = recovery_side_;
      recovery_side_ = side;
      Command turn{0.0, cmd.w};
      if (std::abs(turn.w) < p_.recovery_turn || turn.w * side < 0) turn.w = side * p_.recovery_turn;
      cmd = emergencyStop(near, turn, p_.safety) ? Command{} : turn;
      last_command_ = Command{0.0, last_command_.w};
    }
  }
  if (!out.emergency_stop) recovery_side_ = 0;
  cmd = limitCommand(cmd, last_command_, dt, p_.safety);
  last_command_ = cmd;
  return cmd;
}

}  // namespace vs_nav_control
