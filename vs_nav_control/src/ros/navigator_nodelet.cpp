// vs_nav_control/Navigator: target + obstacles + odometry -> cmd_vel (its only publisher),
// navigator/state, navigator/markers, and detector/request while it looks for the poster;
// the action servers navigate_to_reference and navigate_route (a goal's reference goes to the
// detector on landmark/goal, its answer comes back on landmark/goal_status). Parameters,
// conversions, the timer and the actions' wiring only; the behaviour and the controllers are
// in the core (vs_nav_control::Navigator), the goal's life in vs_nav_control::GoalSession, a
// route's in vs_nav_control::RouteSession (with Navigator::handOver between waypoints).
#include <atomic>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <sstream>

#include <actionlib/server/simple_action_server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/Empty.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <vs_nav_common/clock_jump.h>
#include <vs_nav_common/ros/node_health.h>
#include <vs_nav_common/ros/odometry_check.h>
#include <vs_nav_common/ros/param_reader.h>
#include <vs_nav_msgs/GoalReference.h>
#include <vs_nav_msgs/GoalReferenceStatus.h>
#include <vs_nav_msgs/NavigateRouteAction.h>
#include <vs_nav_msgs/NavigateToReferenceAction.h>

#include "conversions.h"
#include "vs_nav_common/pinhole.h"
#include "vs_nav_control/goal_session.h"
#include "vs_nav_control/navigator_parameters.h"
#include "vs_nav_control/route_session.h"

namespace vs_nav_control {

class NavigatorNodelet : public nodelet::Nodelet {
 public:
  /// Unloaded mid-goal: the base must not keep driving on the last command (a base's own
  /// cmd_vel watchdog is the guard when the manager dies instead, docs/robot.md), and the
  /// action's clients hear that the goal ended.
  ~NavigatorNodelet() override {
    timer_.stop();
    std::lock_guard<std::mutex> lock(mutex_);
    if (cmd_pub_ && navigator_) cmd_pub_.publish(geometry_msgs::Twist());
    if (server_ && server_->isActive()) {
      vs_nav_msgs::NavigateToReferenceResult r;
      r.outcome = vs_nav_msgs::NavigateToReferenceResult::FAILED;
      r.reason = "the navigator was unloaded";
      r.position_error = -1.0;
      server_->setAborted(r, r.reason);
    }
    if (route_server_ && route_server_->isActive()) {
      vs_nav_msgs::NavigateRouteResult r;
      r.outcome = vs_nav_msgs::NavigateRouteResult::FAILED;
      r.reason = "the navigator was unloaded";
      r.failed_waypoint = route_ ? static_cast<int>(route_->current()) : -1;
      r.position_error = -1.0;
      route_server_->setAborted(r, r.reason);
    }
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    NavigatorParams p;
    vs_nav_common::ParamReader r(pnh);
    r.read("camera/from_tf", camera_from_tf_);
    r.read("camera/max_misalignment", camera_max_misalignment_);
    base_frame_ = r.text("base_frame", "base_link");
    forEachParameter(p, [&r](const char* key, auto& value) { r.read(key, value); });
    bool ok = true;
    p.servo.law = parseGoalLaw(r.text("servo/law", "IJP"), &ok);
    if (!ok) r.error("~servo/law must be one of IJP IJPU IJC IJCU PBVS HVS");
    p.positioning = parsePositioning(r.text("positioning/scheme", "axis"), &ok);
    if (!ok) r.error("~positioning/scheme must be one of none axis four_step spherical");
    auto& sp = p.avoidance;
    auto& ap = sp.avoidance;
    const std::string method = r.text("avoidance/method", "path_following");
    if (method == "path_following") ap.method = AvoidanceMethod::kPathFollowing;
    else if (method == "potential_field") ap.method = AvoidanceMethod::kPotentialField;
    else r.error("~avoidance/method must be path_following or potential_field");
    const std::string switching = r.text("avoidance/switching", "smooth");
    if (switching == "smooth") ap.switching = Switching::kSmooth;
    else if (switching == "direct") ap.switching = Switching::kDirect;
    else r.error("~avoidance/switching must be smooth or direct");
    sp.robot_radius = p.safety.robot_radius;
    r.read("rate", rate_);
    r.read("wait_for_goal", wait_for_goal_);
    double reference_timeout = 15.0;
    r.read("reference_timeout", reference_timeout);
    r.read("route/switch_distance", route_params_.switch_distance);
    const std::string odom_topic = r.text("odom_topic", "odom");
    style_.frame = r.text("odom_frame", "odom");
    std::string errors = r.errors();
    if (!(rate_ >= 1 && rate_ <= 200)) errors += "~rate must be in 1..200 Hz; ";
    if (!(reference_timeout > 0 && reference_timeout <= 120)) errors += "~reference_timeout must be in (0, 120] s; ";
    if (!(camera_max_misalignment_ >= 0 && camera_max_misalignment_ <= 0.3))
      errors += "~camera/max_misalignment must be in [0, 0.3] rad; ";
    errors += validate(route_params_);
    if (errors.empty()) errors = validate(p);
    health_ = std::make_unique<vs_nav_common::NodeHealth>(nh, getPrivateNodeHandle(), getName());
    if (!errors.empty()) {
      NODELET_FATAL("Navigator: bad parameters, not started (the robot will not move): %s", errors.c_str());
      start_problem_ = "bad parameters, not started (the robot will not move): " + errors;
      health_->setState([this](vs_nav_common::NodeHealth::Status& s) {
        s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, start_problem_);
      });
      return;
    }
    health_->addInput("odometry", 0.5);
    health_->addInput("target", 1.0);
    health_->addInput("obstacles", 1.0);
    health_->addInput("camera_info", 0.0);
    health_->setState([this](vs_nav_common::NodeHealth::Status& s) { state(s); });
    // everything the callbacks use exists before the first subscription: the manager's
    // threads may call them while onInit still runs (health_ first: its updater's lock is
    // taken before ours when it publishes)
    std::lock_guard<std::mutex> lock(mutex_);
    params_ = p;
    if (camera_from_tf_) {
      tf_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
    }
    style_.d0 = ap.d0;
    style_.d_plus = ap.d_plus;
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    state_pub_ = nh.advertise<vs_nav_msgs::NavigatorState>("navigator/state", 10);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("navigator/markers", 2);
    request_pub_ = nh.advertise<std_msgs::Empty>("detector/request", 2);
    odom_sub_ = nh.subscribe(odom_topic, 20, &NavigatorNodelet::onOdom, this);
    target_sub_ = nh.subscribe("target", 5, &NavigatorNodelet::onTarget, this);
    obstacles_sub_ = nh.subscribe("obstacles", 5, &NavigatorNodelet::onObstacles, this);
    info_sub_ = nh.subscribe("camera/camera_info", 1, &NavigatorNodelet::onInfo, this);
    session_ = GoalSession(reference_timeout);
    goal_pub_ = nh.advertise<vs_nav_msgs::GoalReference>("landmark/goal", 1, true);
    goal_status_sub_ = nh.subscribe("landmark/goal_status", 5, &NavigatorNodelet::onGoalStatus, this);
    startActionServers();
    if (!wait_for_goal_) {
      // the launch's reference (the detector's ~reference_image or the simulator's): at once
      // (the navigator itself once the camera's mounting is known)
      session_.startLaunchReference(ros::Time::now().toSec());
      goal_started_ = ros::Time::now().toSec();
    }
    timer_ = nh.createTimer(ros::Duration(1.0 / rate_), &NavigatorNodelet::onTimer, this);
    NODELET_INFO("Navigator: %s, positioning %s below %.1f m, avoidance %s/%s d0 %.2f d+ %.2f, %.0f Hz; %s",
                 toString(p.servo.law), toString(p.positioning), p.positioning_distance, method.c_str(),
                 switching.c_str(), ap.d0, ap.d_plus, rate_,
                 wait_for_goal_ ? "idle until a goal (actions navigate_to_reference, navigate_route)"
                                : "driving to the launch's reference");
  }

  /// /diagnostics: the goal, the behaviour and why the robot does not move.
  void state(vs_nav_common::NodeHealth::Status& s) {
    using diagnostic_msgs::DiagnosticStatus;
    std::lock_guard<std::mutex> lock(mutex_);
    const char* goal = session_.state() == GoalSession::State::kIdle                  ? "idle (no goal)"
                       : session_.state() == GoalSession::State::kWaitingForReference ? "waiting for the detector"
                                                                                      : "running";
    s.add("goal", goal);
    s.add("goal id", session_.goalId());
    s.add("camera mounting", mount_ ? "known (tf)" : mount_problem_.empty() ? "not yet" : mount_problem_);
    const std::string behaviour = last_state_ ? last_state_->behaviour : "IDLE";
    s.add("behaviour", behaviour);
    s.add("last transition", last_transition_);
    if (last_state_) {
      s.add("missing inputs", last_state_->missing);
      s.add("last input refused", last_state_->rejected);
      s.add("emergency stop", last_state_->emergency_stop ? "yes" : "no");
    }
    const bool running = session_.state() == GoalSession::State::kActive;
    if (running && !navigator_ && !mount_problem_.empty())
      s.summary(DiagnosticStatus::ERROR, "a goal, but the camera's mounting is unknown: " + mount_problem_);
    else if (running && !navigator_)
      s.summary(DiagnosticStatus::WARN, "a goal, waiting for the camera's mounting (no camera_info yet)");
    else if (running && last_state_ && !last_state_->missing.empty())
      s.summary(DiagnosticStatus::WARN, "stopped, missing input: " + last_state_->missing);
    else if (running && last_state_ && last_state_->emergency_stop)
      s.summary(DiagnosticStatus::WARN, "emergency stop: something in the robot's way");
    else if (behaviour == "FAILED" && last_state_)
      s.summary(DiagnosticStatus::WARN, "the last goal failed: " + last_state_->failure);
    else
      s.summaryf(DiagnosticStatus::OK, "%s, %s", goal, behaviour.c_str());
  }

  void refused(const std::string& why) {
    if (!why.empty()) NODELET_WARN_THROTTLE(2.0, "Navigator: input refused: %s", why.c_str());
  }

  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    const std::string why = vs_nav_common::odometryProblem(*m);
    if (!why.empty()) return refused("odometry: " + why);  // not a sample: the input goes stale
    health_->tick("odometry");
    std::lock_guard<std::mutex> lock(mutex_);
    if (navigator_) refused(navigator_->onOdometry(fromMsg(*m)));
  }
  void onTarget(const vs_nav_msgs::Target::ConstPtr& m) {
    health_->tick("target");
    std::lock_guard<std::mutex> lock(mutex_);
    target_status_ = m->status;
    last_detection_ = m->last_detection;
    if (!navigator_ || !session_.active()) return;
    TargetObservation t = fromMsg(*m);
    if (m->goal_id != session_.goalId()) {
      if (!route_) return;  // another goal's poster
      // a route's previous waypoint's poster, until the tracker has the next reference: the
      // camera is alive, the next poster not seen
      t = TargetObservation{};
      t.stamp = m->header.stamp.toSec();
      t.last_detection = -1.0;
    }
    const std::string why = navigator_->onTarget(t);
    refused(why);
    // a fresh image: command from it at once (image-to-command latency), the timer covers
    // the cycles without images
    const ros::Time now = ros::Time::now();
    if (why.empty() && !now.isZero() && !m->header.stamp.isZero()) cycle(now, (now - m->header.stamp).toSec());
  }
  void onObstacles(const vs_nav_msgs::ObstacleArray::ConstPtr& m) {
    health_->tick("obstacles");
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    const ObstacleObservation o = fromMsg(*m, &why);
    if (!why.empty()) {
      refused(why);  // a bad scan is no laser: the stamp is not refreshed, the robot stops
      return;
    }
    if (navigator_) refused(navigator_->onObstacles(o));
  }
  /// The running goal's navigator, once the camera's mounting is known (a goal sent as the
  /// robot comes up waits for its first camera_info and tf); a goal that has waited longer
  /// than max_missing_time fails saying why (mutex held).
  void awaitNavigator(double now) {
    if (!session_.active() || navigator_) return;
    try {
      if (makeNavigator(session_.goalId() == 0 ? params_ : goal_params_)) {
        if (route_ && route_->waypoint().from_previous) navigator_->startLeg(*route_->waypoint().from_previous);
        NODELET_INFO("Navigator: goal %u: driving", session_.goalId());
        return;
      }
    } catch (const std::invalid_argument& e) {
      session_.fail(e.what());
      return;
    }
    const std::string why = mount_problem_.empty() ? "no camera_info with a frame yet" : mount_problem_;
    if (session_.awaitPrerequisite(now, params_.max_missing_time, "the camera's mounting", why))
      NODELET_WARN_THROTTLE(5.0, "Navigator: a goal, waiting for the camera's mounting: %s", why.c_str());
  }

  /// A navigator for `p` with the camera's mounting (tf's when camera/from_tf); false while
  /// that mounting is unknown.
  bool makeNavigator(const NavigatorParams& p) {
    if (camera_from_tf_ && !mount_) return false;
    navigator_ = std::make_unique<Navigator>(withMount(p));
    if (half_fov_ > 0) navigator_->setHalfFov(half_fov_);
    return true;
  }
  /// `p` with the camera's mounting from tf (when camera/from_tf and it is known).
  NavigatorParams withMount(NavigatorParams p) const {
    if (camera_from_tf_ && mount_) p.mount = *mount_;
    return p;
  }

  /// The camera's mounting from tf: base_frame -> the camera_info's frame (once).
  void lookupMount(const std::string& camera_frame) {
    if (!camera_from_tf_ || !tf_ || mount_ || camera_frame.empty()) return;
    std::string why;
    try {
      const auto T = tf_->lookupTransform(base_frame_, camera_frame, ros::Time(0));
      const Eigen::Isometry3d X = tf2::transformToEigen(T);
      mount_ = cameraMountFromPose(X.linear(), X.translation(), camera_max_misalignment_, &why);
    } catch (const tf2::TransformException& e) {
      why = std::string("no tf from '") + base_frame_ + "' to the camera's frame '" + camera_frame + "' (" + e.what() + ")";
    }
    if (mount_)
      NODELET_INFO("Navigator: camera mounting from tf (%s -> %s): %.3f m ahead, %.3f m left, %.3f m up",
                   base_frame_.c_str(), camera_frame.c_str(), mount_->t_x, mount_->t_y, mount_->height);
    else
      mount_problem_ = why;
  }

  void onInfo(const sensor_msgs::CameraInfo::ConstPtr& m) {
    health_->tick("camera_info");
    std::lock_guard<std::mutex> lock(mutex_);
    lookupMount(m->header.frame_id);
    // the perception's rectified view: P's (K's when P is not given)
    const bool from_P = m->P[0] > 0;
    vs_nav_common::PinholeIntrinsics K;
    K.fx = from_P ? m->P[0] : m->K[0];
    K.cx = from_P ? m->P[2] : m->K[2];
    K.width = static_cast<int>(m->width);
    const double half = K.halfHorizontalFov();
    if (half > 0 && half < M_PI / 2) {
      half_fov_ = half;
      if (navigator_) navigator_->setHalfFov(half);
      NODELET_INFO_ONCE("Navigator: camera half angle of view %.3f rad from camera_info", half);
    }
  }

  void onTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    if (now.isZero()) return;  // simulated clock not running yet
    const double back = clock_.update(now.toSec());
    if (back > 0) clockJumped(now, back);
    if (!restart_servers_at_.isZero() && ros::WallTime::now() >= restart_servers_at_) {
      restart_servers_at_ = ros::WallTime();
      if (goal_arrived_ || route_arrived_) {
        // a goal of the new time came and was not recalled: the servers take it as they are
        NODELET_INFO("Navigator: a goal came after the clock's jump: the action servers kept");
      } else {
        startActionServers();
        NODELET_INFO("Navigator: action servers restarted after the clock's jump: goals stamped by the new time");
      }
    }
    if (!last_cycle_.isZero() && now >= last_cycle_ && (now - last_cycle_).toSec() < 0.5 / rate_) return;
    cycle(now, -1.0);
  }

  void startActionServers() {
    ros::NodeHandle& nh = getNodeHandle();
    server_ = std::make_unique<Server>(nh, "navigate_to_reference", false);
    // actionlib calls these with its own lock held: they only flag, the cycle (holding ours,
    // then actionlib's) does the work — one lock order, no deadlock
    server_->registerGoalCallback([this] { goal_arrived_ = true; });
    server_->registerPreemptCallback([this] { preempt_arrived_ = true; });
    server_->start();
    route_server_ = std::make_unique<RouteServer>(nh, "navigate_route", false);
    route_server_->registerGoalCallback([this] { route_arrived_ = true; });
    route_server_->registerPreemptCallback([this] { route_preempt_arrived_ = true; });
    route_server_->start();
  }

  /// ROS time went back (use_sim_time: a bag looping, a simulator restarted): every input
  /// buffered is of another time. The core starts afresh; an action's goal or route fails
  /// saying so (its progress, an odometric leg, is void); the launch's reference drives on
  /// once the inputs come again (mutex held).
  void clockJumped(const ros::Time& now, double back) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the clock jumped back %.1f s (a bag looping, a simulator restarted): "
                  "every input buffered is void", back);
    const std::string why = buf;
    navigator_.reset();
    last_cycle_ = ros::Time();
    cmd_pub_.publish(geometry_msgs::Twist());
    if (session_.active() && session_.goalId() != 0) {
      NODELET_WARN("Navigator: %s: goal %u fails", why.c_str(), session_.goalId());
      session_.fail(why + "; send the goal again");
      step(now, std::nullopt);
    } else {
      NODELET_WARN("Navigator: %s: starting afresh", why.c_str());
    }
    // actionlib's server recalls every goal stamped before its last one (all of them, now):
    // new servers, once the result above has gone out (a wall-clock second)
    restart_servers_at_ = ros::WallTime::now() + ros::WallDuration(1.0);
  }

  /// The action's events since the last cycle (mutex held).
  void actionEvents() {
    if (goal_arrived_.exchange(false) && server_->isNewGoalAvailable()) {
      preempt_arrived_ = false;  // the new goal's acceptance preempts the old
      acceptGoal();
    } else if (preempt_arrived_.exchange(false) && server_->isActive() && server_->isPreemptRequested()) {
      session_.cancel("cancelled by the client");
      navigator_.reset();
      step(ros::Time::now(), std::nullopt);  // the zero command, the result PREEMPTED
    }
    if (route_arrived_.exchange(false) && route_server_->isNewGoalAvailable()) {
      route_preempt_arrived_ = false;
      acceptRoute();
    } else if (route_preempt_arrived_.exchange(false) && route_server_->isActive() &&
               route_server_->isPreemptRequested()) {
      session_.cancel("cancelled by the client");
      navigator_.reset();
      step(ros::Time::now(), std::nullopt);
    }
  }

  /// The reference of goal `id` to the detector.
  void sendReference(std::uint32_t id, const sensor_msgs::Image& image, const std::vector<double>& region,
                     const std::vector<double>& poster_size) {
    vs_nav_msgs::GoalReference ref;
    ref.header.stamp = ros::Time::now();
    ref.goal_id = id;
    ref.reference = image;
    ref.region = region;
    ref.poster_size = poster_size;
    goal_pub_.publish(ref);
  }

  /// A route from the action: checked whole (a bad waypoint refuses it, naming it), then its
  /// first reference to the detector, as a goal's.
  void acceptRoute() {
    const auto goal = route_server_->acceptNewGoal();
    const double now = ros::Time::now().toSec();
    std::vector<RouteWaypoint> wps;
    for (const auto& w : goal->waypoints) wps.push_back(fromMsg(w));
    const RouteCheck bad = check(wps);
    // a single goal running is preempted by the route, as by a new goal
    if (server_->isActive()) {
      session_.cancel("preempted by a route");
      if (session_.cycle(now).publish_stop) cmd_pub_.publish(geometry_msgs::Twist());
      navigator_.reset();
      finishAction(GoalEnd{GoalOutcome::kPreempted, "preempted by a route"}, now);
    }
    if (!bad.why.empty()) {
      session_.cancel("refused");
      if (session_.cycle(now).publish_stop) cmd_pub_.publish(geometry_msgs::Twist());
      navigator_.reset();
      route_.reset();
      vs_nav_msgs::NavigateRouteResult r;
      r.outcome = vs_nav_msgs::NavigateRouteResult::FAILED;
      r.reason = "route refused: " + bad.why;
      r.failed_waypoint = bad.first_bad;
      r.position_error = -1.0;
      NODELET_ERROR("Navigator: %s", r.reason.c_str());
      route_server_->setAborted(r, r.reason);
      return;
    }
    std::optional<GoalEnd> preempted;
    const std::uint32_t id = session_.begin(now, &preempted);
    if (preempted) NODELET_INFO("Navigator: the goal running was preempted by a route");
    route_.emplace(wps, route_params_, now);
    route_started_ = now;
    route_images_.clear();
    for (const auto& w : goal->waypoints) route_images_.push_back(w);
    goal_params_ = paramsForGoal(params_, wps[0].request);
    navigator_.reset();
    sendReference(id, route_images_[0].reference, route_images_[0].region, route_images_[0].poster_size);
    NODELET_INFO("Navigator: route of %zu waypoints (goal %u): %s first, waiting for the detector", wps.size(), id,
                 route_->label().c_str());
    step(ros::Time::now(), std::nullopt);
  }

  /// After a cycle of a route's navigator: the hand-over to the next waypoint (its reference
  /// to the detector, the navigator keeping its odometry and obstacles), or the route's end.
  /// Returns the output the goal's session is to see (a hand-over is not the goal's end).
  NavigatorOutput routeStep(const ros::Time& now, const NavigatorOutput& out) {
    const std::size_t k = route_->current();
    const auto st = route_->afterCycle(now.toSec(), out, navigator_->tracking());
    if (st != RouteSession::Step::kHandOver) return out;
    const std::size_t n = route_->current();
    goal_params_ = paramsForGoal(params_, route_->waypoint().request);
    navigator_ = navigator_->handOver(withMount(goal_params_), route_->waypoint().from_previous);
    if (half_fov_ > 0) navigator_->setHalfFov(half_fov_);
    const std::uint32_t id = session_.nextReference(now.toSec());
    sendReference(id, route_images_[n].reference, route_images_[n].region, route_images_[n].poster_size);
    NODELET_INFO("Navigator: route: %s %s after %.1f s; %s next (goal %u)%s", route_->label(k).c_str(),
                 out.behaviour == Behaviour::kGoalReached ? "reached" : "passed", route_->records().back().leg_duration,
                 route_->label().c_str(), id,
                 route_->waypoint().from_previous ? ", on the odometric leg" : ", looking for its poster");
    NavigatorOutput going = out;
    going.behaviour = navigator_->behaviour();
    going.failure.clear();
    return going;
  }

  /// A goal from the action: checked, then its reference to the detector; the navigator
  /// waits (no command) until the detector has it.
  void acceptGoal() {
    const auto goal = server_->acceptNewGoal();  // a goal running is set PREEMPTED by actionlib
    const double now = ros::Time::now().toSec();
    if (route_) {
      session_.cancel("preempted by a new goal");
      if (session_.cycle(now).publish_stop) cmd_pub_.publish(geometry_msgs::Twist());
      navigator_.reset();
      finishAction(GoalEnd{GoalOutcome::kPreempted, "preempted by a new goal"}, now);
    }
    GoalRequest req;
    req.image_width = static_cast<int>(goal->reference.width);
    req.image_height = static_cast<int>(goal->reference.height);
    req.region = goal->region;
    req.poster_size = goal->poster_size;
    req.position_tolerance = goal->position_tolerance;
    req.heading_tolerance = goal->heading_tolerance;
    std::optional<GoalEnd> preempted;
    const std::string bad = validate(req);
    if (!bad.empty()) {
      session_.cancel("refused");  // whatever ran stops (actionlib has set it PREEMPTED)
      if (session_.cycle(now).publish_stop) cmd_pub_.publish(geometry_msgs::Twist());
      navigator_.reset();
      finishAction(GoalEnd{GoalOutcome::kFailed, "goal refused: " + bad}, now, false);
      return;
    }
    const std::uint32_t id = session_.begin(now, &preempted);
    if (preempted) NODELET_INFO("Navigator: the goal running was preempted by a new one");
    goal_params_ = paramsForGoal(params_, req);
    navigator_.reset();  // no command until the detector has the new reference
    sendReference(id, goal->reference, goal->region, goal->poster_size);
    NODELET_INFO("Navigator: goal %u (%ux%u reference, %s region, poster size %s): waiting for the detector", id,
                 goal->reference.width, goal->reference.height, goal->region.empty() ? "whole-image" : "given",
                 goal->poster_size.empty() ? "not given" : "given");
    step(ros::Time::now(), std::nullopt);  // a preempted goal's robot stops now
  }

  void onGoalStatus(const vs_nav_msgs::GoalReferenceStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = ros::Time::now().toSec();
    const bool was_waiting = session_.state() == GoalSession::State::kWaitingForReference && m->goal_id == session_.goalId();
    session_.onReferenceStatus(m->goal_id, m->accepted, m->reason, now);
    if (was_waiting && session_.active()) {
      goal_started_ = now;
      last_goal_pose_.reset();
      last_state_.reset();
      last_transition_.clear();
      NODELET_INFO("Navigator: goal %u: the detector has the reference (%u features)", m->goal_id, m->features);
      awaitNavigator(now);
    }
    step(ros::Time::now(), std::nullopt);
  }

  /// The goal's session after a cycle: the owed stop, the action's result and feedback.
  void step(const ros::Time& now, const std::optional<NavigatorOutput>& out) {
    const auto c = session_.cycle(now.toSec(), out ? std::optional<Behaviour>(out->behaviour) : std::nullopt,
                                  out ? out->failure : std::string());
    if (c.publish_stop) cmd_pub_.publish(geometry_msgs::Twist());
    if (c.ended) {
      finishAction(*c.ended, now.toSec());
      navigator_.reset();
    }
    const bool any_active = server_->isActive() || route_server_->isActive();
    if (!any_active || (!out && session_.state() != GoalSession::State::kWaitingForReference) ||
        !session_.feedbackDue(now.toSec()))
      return;
    if (route_ && route_server_->isActive()) {
      vs_nav_msgs::NavigateRouteFeedback f;
      f.waypoint = static_cast<std::uint32_t>(route_->current());
      f.waypoints = static_cast<std::uint32_t>(route_->size());
      f.name = route_->waypoint().name;
      f.behaviour = out ? toString(out->behaviour) : "WAITING_FOR_REFERENCE";
      f.target_status = out ? targetStatusName(target_status_) : "lost";
      const GoalError e = goalError(out ? out->goal_pose : std::nullopt);
      f.distance = e.distance;
      f.heading_error = e.heading;
      route_server_->publishFeedback(f);
      return;
    }
    if (out) {
      vs_nav_msgs::NavigateToReferenceFeedback f;
      f.behaviour = toString(out->behaviour);
      f.target_status = targetStatusName(target_status_);
      const GoalError e = goalError(out->goal_pose);
      f.distance = e.distance;
      f.heading_error = e.heading;
      f.since_detection = last_detection_.isZero() ? -1.0 : (now - last_detection_).toSec();
      server_->publishFeedback(f);
    } else {
      vs_nav_msgs::NavigateToReferenceFeedback f;
      f.behaviour = "WAITING_FOR_REFERENCE";
      f.target_status = "lost";
      f.distance = -1.0;
      f.since_detection = -1.0;
      server_->publishFeedback(f);
    }
  }

  /// `numbered`: the goal got an id (a refused one did not)
  void finishAction(const GoalEnd& e, double now, bool numbered = true) {
    const std::string which = numbered ? "goal " + std::to_string(session_.goalId()) : std::string("a new goal");
    if (route_) {
      finishRoute(e, now);
      return;
    }
    if (e.outcome == GoalOutcome::kFailed) NODELET_ERROR("Navigator: %s FAILED: %s", which.c_str(), e.reason.c_str());
    else NODELET_INFO("Navigator: %s %s: %s", which.c_str(), toString(e.outcome), e.reason.c_str());
    if (!server_->isActive()) return;  // the launch's reference: no action goal to answer
    vs_nav_msgs::NavigateToReferenceResult r;
    r.outcome = static_cast<std::uint8_t>(e.outcome);
    r.reason = e.reason;
    const GoalError g = goalError(last_goal_pose_);
    r.position_error = g.distance;
    r.heading_error = g.heading;
    r.duration = now - goal_started_;
    if (e.outcome == GoalOutcome::kGoalReached) server_->setSucceeded(r, e.reason);
    else if (e.outcome == GoalOutcome::kFailed) server_->setAborted(r, e.reason);
    else server_->setPreempted(r, e.reason);
  }

  /// A route's end: the result says which waypoints were reached and, else, where and why.
  void finishRoute(const GoalEnd& e, double now) {
    vs_nav_msgs::NavigateRouteResult r;
    r.outcome = static_cast<std::uint8_t>(e.outcome);
    const auto& rec = route_->records();
    r.reached = static_cast<std::uint32_t>(rec.size());
    const bool all = e.outcome == GoalOutcome::kGoalReached && rec.size() == route_->size();
    r.failed_waypoint = all ? -1 : static_cast<int>(route_->current());
    r.reason = all ? "route completed: " + std::to_string(rec.size()) + " waypoints reached"
               : !route_->failure().empty() && e.outcome == GoalOutcome::kFailed ? route_->failure()
                                                                                : route_->label() + ": " + e.reason;
    for (const auto& w : rec) {
      r.reached_at.push_back(w.reached_at);
      r.leg_duration.push_back(w.leg_duration);
      r.losses.push_back(w.losses);
      r.searches.push_back(w.searches);
    }
    const GoalError g = route_->lastStopError();
    r.position_error = g.distance;
    r.heading_error = g.heading;
    r.duration = now - route_started_;
    if (all) NODELET_INFO("Navigator: %s", r.reason.c_str());
    else NODELET_ERROR("Navigator: route %s: %s", toString(e.outcome), r.reason.c_str());
    route_.reset();
    route_images_.clear();
    if (!route_server_->isActive()) return;
    if (all) route_server_->setSucceeded(r, r.reason);
    else if (e.outcome == GoalOutcome::kPreempted) route_server_->setPreempted(r, r.reason);
    else route_server_->setAborted(r, r.reason);
  }

  static std::string targetStatusName(std::uint8_t s) {
    switch (s) {
      case vs_nav_msgs::Target::TRACKING: return "tracking";
      case vs_nav_msgs::Target::ESTIMATED: return "estimated";
      case vs_nav_msgs::Target::BEHIND_CAMERA: return "behind_camera";
      default: return "lost";
    }
  }

  /// one control cycle (mutex held); image_latency < 0: not triggered by an image
  void cycle(const ros::Time& now, double image_latency) {
    last_cycle_ = now;
    actionEvents();
    awaitNavigator(now.toSec());
    if (!session_.active() || !navigator_) {
      // idle (no goal, or its reference not yet with the detector): no cmd_vel at all
      step(now, std::nullopt);
      vs_nav_msgs::NavigatorState idle;
      if (last_state_) idle = *last_state_;  // the last goal's end, as it was
      else idle.behaviour = session_.state() == GoalSession::State::kWaitingForReference ? "WAITING_FOR_REFERENCE" : "IDLE";
      if (session_.state() == GoalSession::State::kWaitingForReference) idle.behaviour = "WAITING_FOR_REFERENCE";
      idle.route_waypoint = route_ ? static_cast<int>(route_->current()) : -1;
      idle.route_waypoints = route_ ? static_cast<int>(route_->size()) : 0;
      idle.header.stamp = now;
      idle.header.frame_id = style_.frame;
      idle.cmd = geometry_msgs::Twist();
      state_pub_.publish(idle);
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const NavigatorOutput out = navigator_->update(now.toSec());
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    cmd_pub_.publish(toTwist(out.command));
    if (out.goal_pose) last_goal_pose_ = out.goal_pose;
    if (out.request_detection) request_pub_.publish(std_msgs::Empty());
    if (out.transition) {
      std::ostringstream os;
      os << toString(out.transition->from) << " -> " << toString(out.transition->to) << ": " << out.transition->cause;
      last_transition_ = os.str();
      last_transition_time_ = out.transition->stamp;
      if (out.transition->to == Behaviour::kFailed) NODELET_ERROR("Navigator: %s", last_transition_.c_str());
      else NODELET_INFO("Navigator: %s", last_transition_.c_str());
    }
    if (!out.notice.empty()) NODELET_WARN("Navigator: %s", out.notice.c_str());
    if (!out.missing.empty()) NODELET_WARN_THROTTLE(2.0, "Navigator: stopped, missing input: %s", out.missing.c_str());
    if (out.emergency_stop) NODELET_WARN_THROTTLE(1.0, "Navigator: emergency stop (something in the robot's way)");
    auto state = toStateMsg(out, last_transition_, last_transition_time_, us);
    state.image_latency = image_latency;
    state.route_waypoint = route_ ? static_cast<int>(route_->current()) : -1;
    state.route_waypoints = route_ ? static_cast<int>(route_->size()) : 0;
    state_pub_.publish(state);
    last_state_ = state;
    if (markers_pub_.getNumSubscribers() > 0) markers_pub_.publish(toMarkers(out, now, style_));
    step(now, route_ ? routeStep(now, out) : out);
  }

  using Server = actionlib::SimpleActionServer<vs_nav_msgs::NavigateToReferenceAction>;
  using RouteServer = actionlib::SimpleActionServer<vs_nav_msgs::NavigateRouteAction>;
  std::unique_ptr<RouteServer> route_server_;
  std::atomic<bool> route_arrived_{false}, route_preempt_arrived_{false};
  RouteParams route_params_;
  std::optional<RouteSession> route_;                   ///< the route running (none: a single goal, or idle)
  std::vector<vs_nav_msgs::RouteWaypoint> route_images_;  ///< its waypoints' references, sent one at a time
  double route_started_ = 0.0;
  std::mutex mutex_;
  NavigatorParams params_, goal_params_;
  bool wait_for_goal_ = true;
  GoalSession session_;
  std::unique_ptr<Navigator> navigator_;  ///< the running goal's (none while idle)
  std::unique_ptr<Server> server_;
  std::atomic<bool> goal_arrived_{false}, preempt_arrived_{false};
  bool camera_from_tf_ = true;
  double camera_max_misalignment_ = 0.035;
  std::string base_frame_ = "base_link";
  std::optional<CameraMount> mount_;  ///< from tf (camera/from_tf), once known
  std::string mount_problem_;         ///< why it is not known
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  double half_fov_ = -1.0;                ///< rad, from camera_info (-1: not yet)
  std::uint8_t target_status_ = vs_nav_msgs::Target::LOST;
  ros::Time last_detection_;
  std::optional<Pose2D> last_goal_pose_;
  double goal_started_ = 0.0;
  std::optional<vs_nav_msgs::NavigatorState> last_state_;
  ros::Publisher goal_pub_;
  ros::Subscriber goal_status_sub_;
  double rate_ = 20.0;
  MarkerStyle style_;
  std::string last_transition_;
  double last_transition_time_ = 0.0;
  ros::Time last_cycle_;
  vs_nav_common::ClockJump clock_;  // ROS time going back (use_sim_time): clockJumped
  ros::WallTime restart_servers_at_;  // after a jump (zero: none due)
  ros::Publisher cmd_pub_, state_pub_, markers_pub_, request_pub_;
  std::string start_problem_;  ///< why it did not start ("" = it did)
  std::unique_ptr<vs_nav_common::NodeHealth> health_;
  ros::Subscriber odom_sub_, target_sub_, obstacles_sub_, info_sub_;
  ros::Timer timer_;
};

}  // namespace vs_nav_control

PLUGINLIB_EXPORT_CLASS(vs_nav_control::NavigatorNodelet, nodelet::Nodelet)
