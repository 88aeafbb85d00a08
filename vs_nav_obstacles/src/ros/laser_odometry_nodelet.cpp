// vs_nav_obstacles/LaserOdometry: /scan + /odom (the wheels) -> /laser_odom: the scans'
// heading, the wheels' distance (core: vs_nav_obstacles/laser_odometry.h). The stereo
// odometry's bridge over pairs it cannot trust (its ~bridge_odom_topic). Each scan is
// processed once the wheel odometry has passed its stamp (its pose there interpolated); every
// wheel odometry message is republished moved onto the laser odometry, while its heading is
// the scans' (the last scan matched, at most ~max_scan_age old; with ~publish_unmatched also
// over refused or missing scans, the wheels' heading carrying it). The stereo odometry's
// heading source (its ~heading_odom_topic). No tf (the odom -> base_link tree stays the
// wheels'). Parameters, conversions and publishing only.
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <vs_nav_common/ros/node_health.h>
#include <vs_nav_common/ros/odometry_check.h>
#include "conversions.h"
#include "ros_helpers.h"
#include "vs_nav_obstacles/laser_odometry.h"

namespace vs_nav_obstacles {

class LaserOdometryNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    LaserOdometryParams p;
    ParamReader r(pnh);
    auto num = [&](const char* name, double& v) { r.read(name, v); };
    auto integer = [&](const char* name, int& v) { r.read(name, v); };
    num("match/max_correspondence", p.match.max_correspondence);
    integer("match/max_iterations", p.match.max_iterations);
    integer("match/search_beams", p.match.search_beams);
    num("match/min_paired_fraction", p.match.min_paired_fraction);
    integer("match/min_pairs", p.match.min_pairs);
    num("match/max_rms", p.match.max_rms);
    num("match/huber", p.match.huber);
    num("key_max_angle", p.key_max_angle);
    num("key_max_distance", p.key_max_distance);
    num("max_heading_gap", p.max_heading_gap);
    num("transform_timeout", tf_timeout_);
    double max_scan_age = 0.5;  // s: /laser_odom stops when the last scan is older
    num("max_scan_age", max_scan_age);
    const bool publish_unmatched = r.flag("publish_unmatched", false);
    base_frame_ = r.text("base_frame", "base_link");
    odom_frame_ = r.text("odom_frame", "laser_odom");
    std::string errors = r.errors() + validate(p);
    if (!(tf_timeout_ >= 0)) errors += "transform_timeout must be >= 0 s; ";
    if (!(max_scan_age > 0)) errors += "max_scan_age must be > 0 s; ";
    if (base_frame_.empty() || odom_frame_.empty()) errors += "base_frame and odom_frame must not be empty; ";
    health_ = std::make_unique<vs_nav_common::NodeHealth>(nh, pnh, getName());
    if (!errors.empty()) {
      NODELET_FATAL("LaserOdometry: bad parameters, not started: %s", errors.c_str());
      const std::string why = "bad parameters, not started: " + errors;
      health_->setState([why](vs_nav_common::NodeHealth::Status& s) {
        s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, why);
      });
      return;  // nothing subscribed: nothing published
    }
    freshness_ = HeadingFreshness(max_scan_age, publish_unmatched);
    health_->addInput("scan", max_scan_age);
    health_->addInput("odometry", 0.5);
    health_->setState([this](vs_nav_common::NodeHealth::Status& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!odometry_) s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no scan matched yet");
      else if (freshness_.matched()) s.summary(diagnostic_msgs::DiagnosticStatus::OK, "the heading from the scans");
      else s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "the last scan did not match: the wheel odometry's heading");
    });
    params_ = p;
    tf_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
    pub_ = nh.advertise<nav_msgs::Odometry>("laser_odom", 20);
    scan_sub_ = nh.subscribe("scan", 5, &LaserOdometryNodelet::onScan, this);
    odom_sub_ = nh.subscribe("odom", 50, &LaserOdometryNodelet::onOdom, this);
    NODELET_INFO("LaserOdometry: /scan + /odom -> /laser_odom (frame %s), keys every %.2f rad / %.2f m", odom_frame_.c_str(),
                 p.key_max_angle, p.key_max_distance);
  }

  static Pose2D poseOf(const nav_msgs::Odometry& o) {
    return Pose2D{o.pose.pose.position.x, o.pose.pose.position.y, tf2::getYaw(o.pose.pose.orientation)};
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& scan) {
    health_->tick("scan");
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) NODELET_WARN_THROTTLE(2.0, "LaserOdometry: a scan dropped: no wheel odometry past its stamp yet");
    pending_ = scan;
    tryPending();
  }

  void onOdom(const nav_msgs::Odometry::ConstPtr& odom) {
    const std::string why = vs_nav_common::odometryProblem(*odom);
    if (!why.empty()) {
      NODELET_WARN_THROTTLE(2.0, "LaserOdometry: wheel odometry ignored: %s", why.c_str());
      return;
    }
    health_->tick("odometry");
    std::lock_guard<std::mutex> lock(mutex_);
    const Pose2D w = poseOf(*odom);
    const double stamp = odom->header.stamp.toSec();
    if (!wheel_.add(stamp, w)) {
      NODELET_WARN("LaserOdometry: the wheel odometry went back in time (a reset, a bag looping): starting again");
      wheel_.clear();
      pending_.reset();
      odometry_.reset();
      freshness_.reset();
      wheel_.add(stamp, w);
    }
    tryPending();
    if (!odometry_ || !odometry_->started()) return;
    const std::string not_now = freshness_.whyNot(stamp);
    if (!not_now.empty()) {
      NODELET_WARN_THROTTLE(5.0, "LaserOdometry: /laser_odom not published: %s", not_now.c_str());
      return;
    }
    nav_msgs::Odometry out = *odom;
    out.header.frame_id = odom_frame_;
    out.child_frame_id = base_frame_;
    const Pose2D f = *odometry_->poseAt(w);
    out.pose.pose.position.x = f.x;
    out.pose.pose.position.y = f.y;
    out.pose.pose.orientation.z = std::sin(f.theta / 2);
    out.pose.pose.orientation.w = std::cos(f.theta / 2);
    out.pose.pose.orientation.x = out.pose.pose.orientation.y = 0;
    pub_.publish(out);  // the twist (base_link) is the wheels'
  }

  /// The pending scan, once the wheel odometry has passed its stamp (a newer scan replaces
  /// it); dropped when it is older than the wheel poses held.
  void tryPending() {
    if (!pending_ || wheel_.empty()) return;
    const double t = pending_->header.stamp.toSec();
    if (wheel_.newest().stamp < t) return;  // not yet
    const std::optional<Pose2D> at = poseAtStamp(wheel_, t);
    const auto scan = pending_;
    pending_.reset();
    std::string why;
    ScanInput in = toScanInput(*scan);
    if (validateScan(in, &why) != ScanStatus::kOk) {
      NODELET_WARN_THROTTLE(2.0, "LaserOdometry: scan refused: %s", why.c_str());
      freshness_.scanLost();
      return;
    }
    if (!at) {
      NODELET_WARN_THROTTLE(2.0, "LaserOdometry: a scan older than the wheel odometry held: dropped");
      freshness_.scanLost();
      return;
    }
    LaserMounting mount;
    if (!mount_.lookup(*tf_, base_frame_, *scan, tf_timeout_, mount, &why)) {
      NODELET_WARN_THROTTLE(2.0, "LaserOdometry: scan dropped: %s", why.c_str());
      freshness_.scanLost();
      return;
    }
    in = upright(in, mount);
    const Pose2D laser = mount.pose;
    if (!odometry_) {
      try {
        odometry_.emplace(params_, laser);
      } catch (const std::invalid_argument& e) {
        NODELET_ERROR_THROTTLE(2.0, "LaserOdometry: %s: scan dropped", e.what());
        freshness_.scanLost();
        return;
      }
    }
    const LaserOdometry::Update u = odometry_->addScan(in, *at);
    freshness_.scanProcessed(t, u.heading_from_scans);
    if (!u.matched && !u.match.reason.empty())  // (the first scan tries no match)
      NODELET_WARN_THROTTLE(2.0, "LaserOdometry: %s", u.reason.c_str());
  }

  std::mutex mutex_;
  LaserOdometryParams params_;
  std::optional<LaserOdometry> odometry_;  ///< made at the first scan (the laser's mount from tf)
  WheelPoses wheel_{1000, 2.0};  ///< the wheel odometry's last 2 s
  sensor_msgs::LaserScan::ConstPtr pending_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  LaserMount mount_;
  ros::Publisher pub_;
  ros::Subscriber scan_sub_, odom_sub_;
  std::string base_frame_ = "base_link", odom_frame_ = "laser_odom";
  double tf_timeout_ = 0.1;
  HeadingFreshness freshness_{0.5, false};  ///< whether /laser_odom goes out: the scans' heading, fresh
  std::unique_ptr<vs_nav_common::NodeHealth> health_;
};

}  // namespace vs_nav_obstacles

PLUGINLIB_EXPORT_CLASS(vs_nav_obstacles::LaserOdometryNodelet, nodelet::Nodelet)
