// vs_nav_control/Navigator: target + obstacles + odometry -> cmd_vel (its only publisher),
// navigator/state, navigator/markers, and detector/request while it looks for the poster. Parameters, conversions and the timer only; the
// behaviour and the controllers are in the core (vs_nav_control::Navigator).
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <sstream>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/Empty.h>

#include "conversions.h"

namespace vs_nav_control {

namespace {

/// Reads private parameters into the core's structs; collects every problem.
class ParamReader {
 public:
  explicit ParamReader(ros::NodeHandle& pnh) : pnh_(pnh) {}
  void num(const std::string& name, double& v) {
    if (!pnh_.hasParam(name)) return;
    double d;
    int i;
    if (pnh_.getParam(name, d)) v = d;
    else if (pnh_.getParam(name, i)) v = i;
    else err_ << "~" << name << " must be a number; ";
  }
  void integer(const std::string& name, int& v) {
    if (!pnh_.hasParam(name)) return;
    if (!pnh_.getParam(name, v)) err_ << "~" << name << " must be an integer; ";
  }
  void flag(const std::string& name, bool& v) {
    if (!pnh_.hasParam(name)) return;
    if (!pnh_.getParam(name, v)) err_ << "~" << name << " must be true or false; ";
  }
  std::string text(const std::string& name, const std::string& def) {
    std::string s = def;
    if (pnh_.hasParam(name) && !pnh_.getParam(name, s)) err_ << "~" << name << " must be a string; ";
    return s;
  }
  void error(const std::string& e) { err_ << e << "; "; }
  std::string errors() const { return err_.str(); }

 private:
  ros::NodeHandle& pnh_;
  std::ostringstream err_;
};

}  // namespace

class NavigatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    NavigatorParams p;
    ParamReader r(pnh);
    r.num("camera/t_x", p.mount.t_x);
    r.num("camera/t_y", p.mount.t_y);
    r.num("camera/height", p.mount.height);
    r.num("half_fov", p.half_fov);
    r.num("view_margin", p.view_margin);
    bool ok = true;
    p.servo.law = parseGoalLaw(r.text("servo/law", "IJP"), &ok);
    if (!ok) r.error("~servo/law must be one of IJP IJPU IJC IJCU PBVS HVS");
    r.num("servo/lambda", p.servo.lambda);
    r.num("servo/v_max", p.servo.v_max);
    r.flag("servo/profiled", p.servo.profiled);
    r.num("servo/e_ref", p.servo.e_ref);
    r.num("servo/z_bar", p.servo.z_bar);
    r.num("servo/w_max", p.servo.w_max);
    r.num("feature_tolerance", p.feature_tolerance);
    r.num("reached/feature_tolerance", p.reached_feature_tolerance);
    r.num("reached/wait", p.reached_wait);
    r.integer("reached/max_refusals", p.reached_max_refusals);
    p.positioning = parsePositioning(r.text("positioning/scheme", "axis"), &ok);
    if (!ok) r.error("~positioning/scheme must be one of none axis four_step spherical");
    r.num("positioning/distance", p.positioning_distance);
    r.num("positioning/check_time", p.positioning_check_time);
    r.num("positioning/force_distance", p.positioning_force_distance);
    auto& pp = p.positioning_params;
    r.num("positioning/k_rho", pp.k_rho);
    r.num("positioning/v_min", pp.v_min);
    r.num("positioning/v_max", pp.v_max);
    r.num("positioning/w_max", pp.w_max);
    r.num("positioning/lookahead", pp.lookahead);
    r.num("positioning/max_heading", pp.max_heading);
    r.num("positioning/k_theta", pp.k_theta);
    r.num("positioning/backup_distance", pp.backup_distance);
    r.num("positioning/max_backup_distance", pp.max_backup_distance);
    r.integer("positioning/max_backups", pp.max_backups);
    r.num("positioning/max_backup_lateral", pp.max_backup_lateral);
    r.num("positioning/lambda", pp.lambda);
    r.num("positioning/k_line", pp.k_line);
    r.num("positioning/lateral_tolerance", pp.lateral_tolerance);
    r.num("positioning/rotation_tolerance", pp.rotation_tolerance);
    r.num("positioning/position_tolerance", pp.position_tolerance);
    r.num("positioning/heading_tolerance", pp.heading_tolerance);
    r.num("positioning/spherical_distance", pp.spherical_distance);
    r.num("positioning/spherical_size", pp.spherical_size);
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
    r.num("avoidance/d0", ap.d0);
    r.num("avoidance/d_plus", ap.d_plus);
    r.num("avoidance/d_e", ap.d_e);
    r.num("avoidance/d_switch", ap.d_switch);
    r.num("avoidance/k", ap.k);
    r.num("avoidance/k_virtual", ap.k_virtual);
    r.num("avoidance/v", ap.v);
    r.num("avoidance/w_max", ap.w_max);
    r.num("avoidance/k1", ap.k1);
    r.num("avoidance/k2", ap.k2);
    r.num("avoidance/kv", ap.kv);
    r.num("avoidance/kw", ap.kw);
    r.num("avoidance/Dx", ap.Dx);
    r.num("avoidance/margin", sp.margin);
    r.num("avoidance/horizon", sp.horizon);
    r.num("avoidance/dt", sp.dt);
    r.num("avoidance/reid_gate", sp.reid_gate);
    r.num("avoidance/switch_margin", sp.switch_margin);
    r.num("avoidance/end_clearance", sp.end_clearance);
    r.num("avoidance/end_horizon", sp.end_horizon);
    r.num("avoidance/side_memory", sp.side_memory);
    r.num("avoidance/same_obstacle_gate", sp.same_obstacle_gate);
    r.num("avoidance/model_free_horizon", sp.model_free_horizon);
    r.num("avoidance/max_hull_extent", sp.max_hull_extent);
    r.num("avoidance/handover_time", sp.handover_time);
    r.num("avoidance/max_speed", sp.max_speed);
    r.num("robot_radius", p.safety.robot_radius);
    sp.robot_radius = p.safety.robot_radius;
    r.num("safety/v_max", p.safety.v_max);
    r.num("safety/w_max", p.safety.w_max);
    r.num("safety/acc_v", p.safety.acc_v);
    r.num("safety/acc_w", p.safety.acc_w);
    r.num("safety/stop_margin", p.safety.stop_margin);
    r.num("safety/stop_time", p.safety.stop_time);
    r.num("reacquisition/lambda_h", p.lambda_h);
    r.num("reacquisition/thr_hc", p.thr_hc);
    r.num("reacquisition/timeout", p.reacquisition_timeout);
    r.num("reacquisition/max_sigma", p.reacquisition_max_sigma);
    r.num("recognition_timeout", p.recognition_timeout);
    r.num("estimation_grace", p.estimation_grace);
    r.num("positioning_blind_time", p.positioning_blind_time);
    r.num("search/speed", p.search_speed);
    r.num("search/step", p.search_step);
    r.num("search/pause", p.search_pause);
    r.num("search/settle", p.search_settle);
    r.num("search/max_angle", p.search_max_angle);
    r.num("max_avoidance_time", p.max_avoidance_time);
    r.integer("max_avoidances", p.max_avoidances);
    r.num("max_mission_time", p.max_mission_time);
    r.num("timeouts/odometry", p.odom_timeout);
    r.num("timeouts/laser", p.laser_timeout);
    r.num("timeouts/camera", p.camera_timeout);
    r.num("max_missing_time", p.max_missing_time);
    r.num("obstacle_memory", p.obstacle_memory);
    r.num("memory_cell", p.memory_cell);
    r.num("recovery_turn", p.recovery_turn);
    r.num("rate", rate_);
    const std::string odom_topic = r.text("odom_topic", "odom");
    style_.frame = r.text("odom_frame", "odom");
    std::string errors = r.errors();
    if (!(rate_ >= 1 && rate_ <= 200)) errors += "~rate must be in 1..200 Hz; ";
    if (errors.empty()) errors = validate(p);
    if (!errors.empty()) {
      NODELET_FATAL("Navigator: bad parameters, not started (the robot will not move): %s", errors.c_str());
      return;
    }
    navigator_ = std::make_unique<Navigator>(p);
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
    timer_ = nh.createTimer(ros::Duration(1.0 / rate_), &NavigatorNodelet::onTimer, this);
    NODELET_INFO("Navigator: %s, positioning %s below %.1f m, avoidance %s/%s d0 %.2f d+ %.2f, %.0f Hz",
                 toString(p.servo.law), toString(p.positioning), p.positioning_distance, method.c_str(),
                 switching.c_str(), ap.d0, ap.d_plus, rate_);
  }

  void refused(const std::string& why) {
    if (!why.empty()) NODELET_WARN_THROTTLE(2.0, "Navigator: input refused: %s", why.c_str());
  }

  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    refused(navigator_->onOdometry(fromMsg(*m)));
  }
  void onTarget(const vs_nav_msgs::Target::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string why = navigator_->onTarget(fromMsg(*m));
    refused(why);
    // a fresh image: command from it at once (image-to-command latency), the timer covers
    // the cycles without images
    const ros::Time now = ros::Time::now();
    if (why.empty() && !now.isZero() && !m->header.stamp.isZero()) cycle(now, (now - m->header.stamp).toSec());
  }
  void onObstacles(const vs_nav_msgs::ObstacleArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    const ObstacleObservation o = fromMsg(*m, &why);
    if (!why.empty()) {
      refused(why);  // a bad scan is no laser: the stamp is not refreshed, the robot stops
      return;
    }
    refused(navigator_->onObstacles(o));
  }
  void onInfo(const sensor_msgs::CameraInfo::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double fx = m->K[0], cx = m->K[2];
    if (!(fx > 0) || m->width == 0) return;
    const double half = std::atan(std::min(cx, m->width - 1.0 - cx) / fx);
    if (navigator_->setHalfFov(half)) {
      NODELET_INFO_ONCE("Navigator: camera half angle of view %.3f rad from camera_info", half);
      info_sub_.shutdown();
    }
  }

  void onTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    if (now.isZero()) return;  // simulated clock not running yet
    if (!last_cycle_.isZero() && now >= last_cycle_ && (now - last_cycle_).toSec() < 0.5 / rate_) return;
    cycle(now, -1.0);
  }

  /// one control cycle (mutex held); image_latency < 0: not triggered by an image
  void cycle(const ros::Time& now, double image_latency) {
    last_cycle_ = now;
    const auto t0 = std::chrono::steady_clock::now();
    const NavigatorOutput out = navigator_->update(now.toSec());
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    cmd_pub_.publish(toTwist(out.command));
    if (out.request_detection) request_pub_.publish(std_msgs::Empty());
    if (out.transition) {
      std::ostringstream os;
      os << toString(out.transition->from) << " -> " << toString(out.transition->to) << ": " << out.transition->cause;
      last_transition_ = os.str();
      last_transition_time_ = out.transition->stamp;
      if (out.transition->to == Behaviour::kFailed) NODELET_ERROR("Navigator: %s", last_transition_.c_str());
      else NODELET_INFO("Navigator: %s", last_transition_.c_str());
    }
    if (!out.missing.empty()) NODELET_WARN_THROTTLE(2.0, "Navigator: stopped, missing input: %s", out.missing.c_str());
    if (out.emergency_stop) NODELET_WARN_THROTTLE(1.0, "Navigator: emergency stop (something in the robot's way)");
    auto state = toStateMsg(out, last_transition_, last_transition_time_, us);
    state.image_latency = image_latency;
    state_pub_.publish(state);
    if (markers_pub_.getNumSubscribers() > 0) markers_pub_.publish(toMarkers(out, now, style_));
  }

  std::mutex mutex_;
  std::unique_ptr<Navigator> navigator_;
  double rate_ = 20.0;
  MarkerStyle style_;
  std::string last_transition_;
  double last_transition_time_ = 0.0;
  ros::Time last_cycle_;
  ros::Publisher cmd_pub_, state_pub_, markers_pub_, request_pub_;
  ros::Subscriber odom_sub_, target_sub_, obstacles_sub_, info_sub_;
  ros::Timer timer_;
};

}  // namespace vs_nav_control

PLUGINLIB_EXPORT_CLASS(vs_nav_control::NavigatorNodelet, nodelet::Nodelet)
