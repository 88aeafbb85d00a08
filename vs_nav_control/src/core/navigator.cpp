#include "vs_nav_control/navigator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "vs_nav_obstacles/pose2d.h"

namespace vs_nav_control {
namespace {

bool finite(const Mat3& m) { return m.allFinite(); }
bool finite(const Vec2& v) { return v.allFinite(); }

std::string fmt(double v, int digits = 2) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

using vs_nav_obstacles::between;
using vs_nav_obstacles::compose;
using vs_nav_obstacles::transformPoint;

bool isIdentity(const Pose2D& d) { return d.x == 0.0 && d.y == 0.0 && d.theta == 0.0; }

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
  if (!(p.search_speed > 0) || !(p.search_step > 0) || !(p.search_pause >= 0) || !(p.search_max_angle > 0) ||
      !(p.search_settle >= 0))
    os << "search_speed, search_step, search_max_angle must be > 0 and search_pause, search_settle >= 0; ";
  if (!(p.search_step < 2 * p.half_fov)) os << "search_step must be < 2 half_fov rad (headings between pauses unseen); ";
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
      positioning_(p.positioning, p.positioning_params),
      supervisor_(p.avoidance),
      T_base_cam_(cameraPose(Pose2D{}, p.mount)) {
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
  else if (!odom_.empty() && s.stamp < odom_.back().stamp)
    why = "odometry stamp went backwards (" + fmt(s.stamp, 3) + " < " + fmt(odom_.back().stamp, 3) + ")";
  if (!why.empty()) return rejected_ = why;
  if (!odom_.empty() && s.stamp == odom_.back().stamp) odom_.back() = s;
  else odom_.push_back(s);
  while (odom_.size() > 2 && odom_.front().stamp < s.stamp - 5.0) odom_.pop_front();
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
  // the memory: what the laser has seen lately, for what it cannot see now
  for (const auto& m : obstacles_)
    for (const auto& q : m.points) {
      const long long ix = static_cast<long long>(std::floor(q.x() / p_.memory_cell));
      const long long iy = static_cast<long long>(std::floor(q.y() / p_.memory_cell));
      memory_[(ix << 32) ^ (iy & 0xffffffffLL)] = Remembered{q, o.stamp};
    }
  memory_flat_.clear();
  for (auto it = memory_.begin(); it != memory_.end();) {
    if (o.stamp - it->second.stamp > p_.obstacle_memory) {
      it = memory_.erase(it);
    } else {
      memory_flat_.push_back(it->second);
      ++it;
    }
  }
  return "";
}

std::optional<Pose2D> Navigator::poseAt(double t) const {
  if (odom_.empty()) return std::nullopt;
  if (t >= odom_.back().stamp) {
    const double dt = t - odom_.back().stamp;
    if (dt > 0.5) return std::nullopt;
    return vs_nav_obstacles::unicycleStep(odom_.back().pose, odom_.back().v, odom_.back().w, dt);
  }
  if (t < odom_.front().stamp - 1e-3) return std::nullopt;
  auto it = std::lower_bound(odom_.begin(), odom_.end(), t,
                             [](const OdometrySample& s, double v) { return s.stamp < v; });
  if (it == odom_.begin()) return it->pose;
  const auto& b = *it;
  const auto& a = *(it - 1);
  return vs_nav_obstacles::interpolate(a.pose, b.pose, (t - a.stamp) / std::max(1e-9, b.stamp - a.stamp));
}

// ---- helpers --------------------------------------------------------------------------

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
    // a pause first: the heading the search starts from is looked at still too
    search_turned_ = search_step_turned_ = 0.0;
    search_pausing_ = true;
    search_phase_start_ = now;
    search_last_theta_ = out.robot.theta;
    const double e = target_point_ ? wrapAngle(targetBearing(out.robot) - out.robot.theta) : 1.0;
    search_direction_ = e >= 0 ? 1.0 : -1.0;
  }
  if (to == Behaviour::kFailed) failure_ = cause;
}

VisualState Navigator::visualStateFrom(const TargetObservation& t, const Pose2D& delta) const {
  VisualState s;
  const std::size_t n = t.corners.size();
  std::vector<double> Z = t.plane ? depthsOnPlane(t.corners, *t.plane) : std::vector<double>(n, p_.servo.z_bar);
  for (double& z : Z)
    if (!std::isfinite(z) || z <= 0.05) z = p_.servo.z_bar;
  if (isIdentity(delta)) {
    s.x = t.corners;
    if (t.plane) s.Z = Z;
    s.H_N = t.H_N;
    s.plane = t.plane;
    return s;
  }
  // the camera moved with the robot by `delta`: the corners' points seen from there
  Eigen::Isometry3d T_d = Eigen::Isometry3d::Identity();
  T_d.translation() = Vec3(delta.x, delta.y, 0);
  T_d.linear() = Eigen::AngleAxisd(delta.theta, Vec3::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d T_pred_now = (T_base_cam_.inverse() * T_d * T_base_cam_).inverse();
  const Mat3 R = T_pred_now.linear();
  const Vec3 tr = T_pred_now.translation();
  double Zmean = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 P = T_pred_now * (Z[i] * Vec3(t.corners[i].x(), t.corners[i].y(), 1.0));
    if (P.z() < 0.05) return VisualState{};  // behind the predicted camera: no features
    s.x.emplace_back(P.x() / P.z(), P.y() / P.z());
    s.Z.push_back(P.z());
    Zmean += Z[i] / double(n);
  }
  if (!t.plane) s.Z.clear();
  Plane pl = t.plane ? *t.plane : Plane{Vec3::UnitZ(), Zmean};
  const Mat3 H_rel = R + tr * pl.n.transpose() / pl.d;  // X' = R X + t on nᵀX = d
  s.H_N = H_rel * t.H_N;
  Plane np;
  np.n = R * pl.n;
  np.d = pl.d + np.n.dot(tr);
  if (t.plane) s.plane = np;
  return s;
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

void Navigator::rememberTarget(const Pose2D& robot) {
  Vec2 c = Vec2::Zero();
  for (const auto& q : target_->corners) c += q / 4.0;
  double Z = p_.servo.z_bar;
  if (target_->plane) {
    const double den = target_->plane->n.dot(Vec3(c.x(), c.y(), 1.0));
    if (den > 1e-6) Z = target_->plane->d / den;
  }
  target_point_ = cameraPose(robot, p_.mount) * (Z * Vec3(c.x(), c.y(), 1.0));
}

bool Navigator::positioningClear(const Pose2D& robot, const Pose2D& goal_pose) const {
  if (!(p_.positioning_check_time > 0)) return true;
  // the points the manoeuvre can reach: it stays about as far from the goal as the robot is
  const Pose2D goal = compose(robot, vs_nav_obstacles::inverse(goal_pose));
  const double reach = std::hypot(goal_pose.x, goal_pose.y) + 2 * p_.positioning_params.max_backup_distance +
                       p_.avoidance.robot_radius + p_.avoidance.margin;
  const vs_nav_obstacles::Points near = pointsWithin(
      memory_flat_, Vec2(goal.x, goal.y), reach, [](const Remembered& m) -> const Vec2& { return m.p; },
      [](const Remembered&) { return true; });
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

double Navigator::targetBearing(const Pose2D& r) const {
  if (!target_point_) return r.theta;
  return std::atan2(target_point_->y() - r.y, target_point_->x() - r.x);
}

Command Navigator::reacquisition(const Pose2D& robot, double* error) const {
  Command c;
  if (haveCorners()) {
    // (3.28)-(3.29) on the estimated corners, (3.27) turning towards them
    *error = std::abs(massCentreX(target_->corners));
    c.w = reacquisitionOmega(target_->corners, p_.lambda_h);
  } else if (target_point_) {
    // no corners (the estimate is behind the camera): the remembered direction
    const double e = wrapAngle(targetBearing(robot) - robot.theta);
    *error = std::abs(e) < M_PI / 2 ? std::abs(std::tan(e)) : 1e9;
    c.w = p_.lambda_h * e;
  } else {
    *error = 1e9;
  }
  return c;
}

std::string Navigator::doubtText() const {
  return "the estimate is too uncertain to turn to (bearing sigma " +
         fmt((target_ ? target_->bearing_sigma : -1.0) * 180 / M_PI, 0) + " deg > " +
         fmt(p_.reacquisition_max_sigma * 180 / M_PI, 0) + ")";
}

bool Navigator::estimatePlausible() const {
  return !target_ || visible() || target_->bearing_sigma < 0 || target_->bearing_sigma <= p_.reacquisition_max_sigma;
}

std::optional<double> Navigator::imageError() const {
  if (!visible() || !servo_) return std::nullopt;
  const VisualState s = visualState(Pose2D{});
  if (s.x.empty()) return std::nullopt;
  return servo_->error(s);
}

bool Navigator::confirmGoal(double now, const std::string& pose_text, NavigatorOutput& out) {
  // the image that confirms is one taken standing still at the goal: one taken before the
  // stop shows where the robot was, not where it stopped
  if (stopped_at_ < 0) stopped_at_ = now;
  const bool still = target_ && target_->stamp >= stopped_at_ + p_.reached_settle;
  const auto e = still ? imageError() : std::nullopt;
  if (!e) {
    // stand still and look; the image must confirm the goal
    if (reached_waiting_since_ < 0) reached_waiting_since_ = now;
    out.request_detection = !visible();
    out.goal_check = "at the goal by the pose (" + pose_text + "), " +
                     (visible() ? std::string("stopped, waiting for an image taken still")
                                : std::string("waiting for the poster to be tracked"));
    if (now - reached_waiting_since_ > p_.reached_wait)
      transition(now, Behaviour::kObjectRecognition,
                 "at the goal by the pose (" + pose_text + ") but the poster is not in view for " +
                     fmt(p_.reached_wait, 1) + " s: the image cannot confirm it",
                 out);
    return true;
  }
  reached_waiting_since_ = -1.0;
  out.feature_error = *e;
  if (*e < p_.reached_feature_tolerance) {
    transition(now, Behaviour::kGoalReached,
               "at the goal: " + pose_text + ", feature error " + fmt(*e, 4) +
                   (positioning_.settled() ? " (settled: lateral error below the manoeuvres' reach)" : ""),
               out);
    return true;
  }
  // the pose says "there", the image does not: not a success; the positioning starts again
  // from the pose the image gives now
  out.goal_check = "the pose says at the goal (" + pose_text + ") but the feature error is " + fmt(*e, 4) + " > " +
                   fmt(p_.reached_feature_tolerance, 4);
  if (++reached_refusals_ > p_.reached_max_refusals) {
    transition(now, Behaviour::kFailed, out.goal_check + ", " + std::to_string(reached_refusals_) + " times", out);
    return true;
  }
  positioning_active_ = false;
  positioning_.reset();
  stopped_at_ = -1.0;
  return false;
}

// ---- the cycle --------------------------------------------------------------------------

NavigatorOutput Navigator::update(double now) {
  NavigatorOutput out;
  out.stamp = now;
  if (!std::isfinite(now)) now = last_update_ >= 0 ? last_update_ : 0.0;
  if (started_ < 0) started_ = entered_ = now;
  const double dt = last_update_ < 0 ? 0.0 : std::clamp(now - last_update_, 0.0, 1.0);
  last_update_ = now;

  // inputs
  std::string missing;
  auto add = [&](const char* what) { missing += (missing.empty() ? "" : ", ") + std::string(what); };
  if (odom_.empty() || now - odom_.back().stamp > p_.odom_timeout) add("odometry");
  if (now - obstacles_stamp_ > p_.laser_timeout) add("laser");
  if (!target_ || now - target_received_ > p_.camera_timeout) add("camera");
  out.missing = missing;
  out.rejected = rejected_;
  const Pose2D robot = odom_.empty() ? Pose2D{} : poseAt(now).value_or(odom_.back().pose);
  out.robot = robot;

  // where the robot was when the target's image was taken
  const Pose2D seen_from = target_ ? poseAt(target_->stamp).value_or(robot) : robot;
  if (target_ && missing.find("camera") == std::string::npos) {
    if (visible()) {
      last_seen_ = target_->stamp;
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
    }
    if (haveCorners()) {
      rememberTarget(seen_from);
      anchor_ = ViewAnchor{seen_from, *target_};
    }
  }
  goal_pose_.reset();
  std::optional<Pose2D> seen;
  if (haveCorners() && target_->plane) seen = poseFromHomography(target_->H_N, *target_->plane, p_.mount);
  // the image is of the robot where it was at the image's stamp: the goal goes into odom
  // from there (a turn during the image's latency is not a heading error), and odometry
  // carries it to now — and on while the poster cannot be projected
  if (seen) goal_odom_ = compose(seen_from, vs_nav_obstacles::inverse(*seen));
  if (goal_odom_ && (seen || positioning_active_)) goal_pose_ = between(*goal_odom_, robot);
  out.goal_pose = goal_pose_;
  if (target_point_) out.target_point = target_point_->head<2>();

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
    const double in_state = now - entered_;
    if (now - started_ > p_.max_mission_time) {
      transition(now, Behaviour::kFailed, "mission longer than " + fmt(p_.max_mission_time, 0) + " s", out);
    } else if (supervisor_.episodes() > p_.max_avoidances) {
      transition(now, Behaviour::kFailed, "more than " + std::to_string(p_.max_avoidances) + " avoidances", out);
    } else {
      switch (behaviour_) {
        case Behaviour::kObjectRecognition: {
          out.controller = "none (recognising)";
          if (visible()) transition(now, Behaviour::kGoalDriven, "poster recognised", out);
          else if (in_state > p_.recognition_timeout)
            transition(now, Behaviour::kSearch, "poster not recognised in " + fmt(p_.recognition_timeout, 1) + " s", out);
          break;
        }
        case Behaviour::kGoalDriven:
        case Behaviour::kCollisionAvoidance: {
          const bool avoiding = behaviour_ == Behaviour::kCollisionAvoidance;
          // positioning may go on blind, on odometry from where vision last put the goal
          const bool on_odometry = positioning_active_ && goal_pose_ && now - last_seen_ <= p_.positioning_blind_time;
          if (!avoiding && !haveCorners() && !on_odometry) {
            if (!target_point_) transition(now, Behaviour::kSearch, "target lost, no estimate", out);
            else if (!estimatePlausible()) transition(now, Behaviour::kSearch, "target lost, " + doubtText(), out);
            else transition(now, Behaviour::kTargetReacquisition, "target lost", out);
            break;
          }
          if (!avoiding && !visible() && !on_odometry && now - last_seen_ > p_.estimation_grace) {
            const std::string why = "poster out of view for " + fmt(now - last_seen_, 1) + " s";
            if (estimatePlausible()) transition(now, Behaviour::kTargetReacquisition, why, out);
            else transition(now, Behaviour::kSearch, why + ", " + doubtText(), out);
            break;
          }
          if (avoiding && now - entered_ > p_.max_avoidance_time) {
            transition(now, Behaviour::kFailed, "avoidance longer than " + fmt(p_.max_avoidance_time, 0) + " s", out);
            break;
          }
          // the goal-driven command now, and the same controller at predicted poses
          if (!positioning_active_ && p_.positioning != PositioningScheme::kNone && goal_pose_ &&
              std::hypot(goal_pose_->x, goal_pose_->y) < p_.positioning_distance) {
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
          Command go;
          GoalPredictor predictor;
          const bool use_target = (haveCorners() && servo_) || (positioning_active_ && goal_pose_);
          const auto& ap = p_.avoidance.avoidance;
          if (use_target) {
            double fe = -1;
            if (positioning_active_ && goal_pose_) {
              bool done = false;
              const HeadingWindow view =
                  visible() ? viewWindow(target_->corners, goal_pose_->theta, p_.half_fov, p_.view_margin) : HeadingWindow{};
              go = positioning_.compute(*goal_pose_, done, view);
              out.positioning_step = positioning_.step();
              if (!done) stopped_at_ = -1.0;
              if (!avoiding && done) {
                const Pose2D at = *goal_pose_;
                if (confirmGoal(now, fmt(100 * std::hypot(at.x, at.y), 1) + " cm, " + fmt(at.theta * 180 / M_PI, 2) + " deg",
                                out))
                  break;
              }
              if (positioning_.failed()) {
                transition(now, Behaviour::kFailed, "positioning: arrived beside the goal too often", out);
                break;
              }
            }
            if (!(positioning_active_ && goal_pose_)) go = goalCommand(Pose2D{}, nullptr, &fe);
            if (servo_ && haveCorners()) {
              const VisualState s = visualState(Pose2D{});
              fe = servo_->error(s);
            }
            out.feature_error = fe;
            if (!avoiding && p_.positioning == PositioningScheme::kNone && visible() && fe >= 0 &&
                fe < p_.feature_tolerance) {
              transition(now, Behaviour::kGoalReached, "feature error " + fmt(fe, 4) + " below tolerance", out);
              break;
            }
            auto pc = std::make_shared<PositioningController>(positioning_);
            predictor = [this, robot, pc](const Pose2D& q, double) {
              return goalCommand(between(robot, q), pc.get(), nullptr);
            };
          } else {
            // no target to servo on: the virtual straight line of §3.5.5.3
            const Pose2D line = supervisor_.lineOrigin();
            auto lineCommand = [line, ap](const Pose2D& q) {
              return Command{ap.v, std::clamp(virtualLineOmega(line, q, ap.v, ap.k_virtual), -ap.w_max, ap.w_max)};
            };
            go = lineCommand(robot);
            predictor = [lineCommand](const Pose2D& q, double) { return lineCommand(q); };
          }
          if (!visible() && target_point_ && !(positioning_active_ && goal_pose_)) {
            // out of view, what will follow the avoidance is re-acquisition (a turn in place
            // towards the target) and then the approach: predict that, not the servo on an
            // estimate the robot will not keep. Positioning on odometry goes on blind: its own
            // roll-out is the one to check
            if (anchor_ && servo_) {
              // the approach is the servo on the corners from there, towards the goal: not a
              // straight line to the poster (ending an avoidance on that prediction let the
              // servo's curve back to the goal's axis run into the obstacle just passed).
              // While avoiding, the goal-driven command is that approach too: the one the
              // roll-outs predict (the servo on corners far out of the view drove the robot
              // into a second obstacle no roll-out saw, at the emergency stop for good)
              predictor = [this](const Pose2D& q, double) { return approachCommand(q); };
              if (avoiding) go = approachCommand(robot);
            } else {
              const Vec2 tp = target_point_->head<2>();
              const double lh = p_.lambda_h, thr = std::atan(p_.thr_hc), v_go = p_.servo.v_max;
              predictor = [tp, lh, thr, v_go](const Pose2D& q, double) {
                const double e = wrapAngle(std::atan2(tp.y() - q.y, tp.x() - q.x) - q.theta);
                return std::abs(e) > thr ? Command{0.0, lh * e} : Command{v_go, lh * e};
              };
            }
          }
          // what the latest scan does not already hold, within the predictions' reach
          const double stamp = obstacles_stamp_;
          remembered_ = pointsWithin(
              memory_flat_, Vec2(robot.x, robot.y), predictionReach(p_.avoidance),
              [](const Remembered& m) -> const Vec2& { return m.p; },
              [stamp](const Remembered& m) { return m.stamp < stamp; });
          const SupervisorOutput s = supervisor_.update(obstacles_, robot, go, predictor, visible(), targetBearing(robot),
                                                        dt, &remembered_);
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
          cmd = s.command;
          if (s.model_free)
            out.controller = "avoidance (model-free)";
          else if (s.active || s.lambda > 0)
            out.controller = s.lambda >= 1.0 ? "avoidance" : (s.lambda > 0 ? "blend" : "goal (avoidance armed)");
          else
            out.controller = positioning_active_ ? std::string("positioning:") + toString(p_.positioning)
                                                 : std::string("ibvs:") + toString(p_.servo.law) +
                                                       (out.positioning_blocked ? " (positioning not clear)" : "");
          if (!use_target && !s.active) out.controller = "virtual line";
          if (s.started || s.handed_over) {
            transition(now, Behaviour::kCollisionAvoidance, s.cause, out);
          } else if (s.ended) {
            if (visible()) transition(now, Behaviour::kGoalDriven, s.cause + ", poster in view", out);
            else if (!(haveCorners() || target_point_))
              transition(now, Behaviour::kSearch, s.cause + ", no estimate of the poster", out);
            else if (!estimatePlausible())
              transition(now, Behaviour::kSearch, s.cause + ", poster out of view, " + doubtText(), out);
            else transition(now, Behaviour::kTargetReacquisition, s.cause + ", poster out of view", out);
          }
          break;
        }
        case Behaviour::kTargetReacquisition: {
          out.controller = "reacquisition";
          double err = 0;
          const Command c = reacquisition(robot, &err);
          if (!haveCorners() && !target_point_) {
            transition(now, Behaviour::kSearch, "no estimate of the target", out);
          } else if (!estimatePlausible()) {
            transition(now, Behaviour::kSearch, doubtText(), out);
          } else if (err < p_.thr_hc) {
            transition(now, Behaviour::kObjectRecognition, "heading aligned (|x_mc| = " + fmt(err, 3) + ")", out);
          } else if (in_state > p_.reacquisition_timeout) {
            transition(now, Behaviour::kSearch, "re-acquisition took longer than " + fmt(p_.reacquisition_timeout, 0) + " s", out);
          } else {
            cmd = c;
          }
          break;
        }
        case Behaviour::kSearch: {
          out.controller = "search";
          search_turned_ += std::abs(wrapAngle(robot.theta - search_last_theta_));
          search_last_theta_ = robot.theta;
          if (visible()) {
            transition(now, Behaviour::kGoalDriven, "poster found while searching", out);
          } else if (search_turned_ > p_.search_max_angle) {
            transition(now, Behaviour::kFailed,
                       "poster not found after turning " + fmt(search_turned_ * 180 / M_PI, 0) + " deg", out);
          } else if (search_pausing_) {
            // still until a detection has looked at a frame taken still (or search_pause)
            const bool looked = target_ && target_->last_detection >= search_phase_start_ + p_.search_settle;
            if (looked || now - search_phase_start_ > p_.search_pause) {
              search_pausing_ = false;
              search_phase_start_ = now;
              search_step_turned_ = search_turned_;
            }
          } else if (search_turned_ - search_step_turned_ >= p_.search_step) {
            search_pausing_ = true;
            search_phase_start_ = now;
          } else {
            cmd = Command{0.0, search_direction_ * p_.search_speed};
          }
          break;
        }
        case Behaviour::kGoalReached:
        case Behaviour::kFailed: break;
      }
    }
  }
  if (behaviour_ == Behaviour::kGoalReached || behaviour_ == Behaviour::kFailed || !missing.empty()) cmd = Command{};
  // looking for the poster: the detector on every frame (the tracker asks at its own rate
  // otherwise, lower while its estimate says the poster is out of view)
  if (!visible() && (behaviour_ == Behaviour::kObjectRecognition || behaviour_ == Behaviour::kTargetReacquisition ||
                     behaviour_ == Behaviour::kSearch))
    out.request_detection = true;

  // safety, always: the emergency stop on the laser's points, then the limits
  if (!cmd.finite()) cmd = Command{};
  if (std::abs(cmd.v) > 0 || std::abs(cmd.w) > 0) {
    const double reach = p_.safety.robot_radius + p_.safety.stop_margin + p_.safety.v_max * p_.safety.stop_time + 0.1;
    std::vector<Vec2> near;
    const Pose2D odom_in_base = vs_nav_obstacles::inverse(robot);
    const Vec2 at(robot.x, robot.y);
    for (const auto& m : memory_flat_)
      if ((m.p - at).squaredNorm() < reach * reach) near.push_back(transformPoint(odom_in_base, m.p));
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
  out.command = cmd;
  out.behaviour = behaviour_;
  out.failure = failure_;
  return out;
}

}  // namespace vs_nav_control
