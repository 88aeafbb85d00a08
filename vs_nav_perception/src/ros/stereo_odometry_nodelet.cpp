// vs_nav_perception/StereoOdometry: stereo visual odometry (Appendix B.6) on the rectified
// pair stereo/{left,right}/image_raw + camera_info. Publishes vo/odom (nav_msgs/Odometry,
// frame ~odom_frame, child ~base_frame, covariances from the fits), vo/info
// (vs_nav_msgs/StereoOdometryInfo, one per pair) and, with ~publish_tf, the transform
// ~odom_frame -> ~base_frame (off by default: base_frame usually has the wheel odometry's
// parent already). Pairs the fit cannot be trusted on are bridged by the wheel odometry on
// ~bridge_odom_topic when it is there, else the last velocity is held for ~hold_time, then
// standstill is assumed. With ~heading_odom_topic (the laser odometry's laser_odom), the
// pose takes that source's heading and the VO's translation steps along it. The maths is in
// the core (vs_nav_perception/stereo_odometry.h).
#include <memory>
#include <mutex>
#include <optional>

#include <opencv2/imgproc.hpp>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <vs_nav_common/ros/node_health.h>
#include <vs_nav_common/ros/odometry_check.h>
#include <vs_nav_msgs/StereoOdometryInfo.h>

#include "image_message.h"
#include "vs_nav_common/ros/param_reader.h"
#include "vs_nav_perception/stereo_pipeline.h"

namespace vs_nav_perception {

class StereoOdometryNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    vs_nav_common::ParamReader r(pnh);
    forEachParameter(params_, [&r](const char* key, auto& value) { r.read(key, value); });
    bridge_topic_ = r.text("bridge_odom_topic", "odom");
    heading_topic_ = r.text("heading_odom_topic", "");
    params_.bridge = !bridge_topic_.empty();
    params_.heading = !heading_topic_.empty();
    odom_frame_ = r.text("odom_frame", "vo_odom");
    base_frame_ = r.text("base_frame", "base_link");
    publish_tf_ = r.flag("publish_tf", false);
    r.read("max_pair_offset", max_pair_offset_);
    std::string errors = r.errors() + validate(params_);
    if (!heading_topic_.empty() && heading_topic_ == bridge_topic_)
      errors += "~heading_odom_topic must differ from ~bridge_odom_topic (the wheel odometry's heading is what it corrects); ";
    if (odom_frame_.empty() || base_frame_.empty()) errors += "~odom_frame and ~base_frame must not be empty; ";
    if (!(max_pair_offset_ >= 0 && max_pair_offset_ <= 0.1))
      errors += "~max_pair_offset must be in [0, 0.1] s (half a frame period at most, or pairs mix frames); ";
    ros::NodeHandle& nh = getNodeHandle();
    health_ = std::make_unique<vs_nav_common::NodeHealth>(nh, pnh, getName());
    if (!errors.empty()) {
      NODELET_FATAL("StereoOdometry: bad parameters, not started: %s", errors.c_str());
      const std::string why = "bad parameters, not started: " + errors;
      health_->setState([why](vs_nav_common::NodeHealth::Status& s) {
        s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, why);
      });
      return;
    }
    pipeline_ = std::make_unique<StereoOdometryPipeline>(params_);  // validated above
    health_->addInput("left image", 1.0);
    health_->addInput("right image", 1.0);
    health_->addInput("pairs", 1.0);
    if (!bridge_topic_.empty()) health_->addInput("wheel odometry", 0.5);
    if (!heading_topic_.empty()) health_->addInput("heading odometry", 1.0);
    health_->setState([this](vs_nav_common::NodeHealth::Status& s) { state(s); });
    tf_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
    if (publish_tf_) tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("vo/odom", 20);
    info_pub_ = nh.advertise<vs_nav_msgs::StereoOdometryInfo>("vo/info", 20);
    left_info_sub_ = nh.subscribe("stereo/left/camera_info", 1, &StereoOdometryNodelet::onLeftInfo, this);
    right_info_sub_ = nh.subscribe("stereo/right/camera_info", 1, &StereoOdometryNodelet::onRightInfo, this);
    // pairs by stamp within ~max_pair_offset (two free-running cameras are a few ms apart)
    left_sub_.subscribe(nh, "stereo/left/image_raw", 3);
    right_sub_.subscribe(nh, "stereo/right/image_raw", 3);
    PairPolicy policy(5);
    policy.setMaxIntervalDuration(ros::Duration(max_pair_offset_));
    sync_ = std::make_unique<message_filters::Synchronizer<PairPolicy>>(static_cast<const PairPolicy&>(policy), left_sub_,
                                                                        right_sub_);
    sync_->registerCallback(&StereoOdometryNodelet::onPair, this);
    left_sub_.registerCallback(&StereoOdometryNodelet::onLeft, this);
    right_sub_.registerCallback(&StereoOdometryNodelet::onRight, this);
    if (!bridge_topic_.empty()) odom_sub_ = nh.subscribe(bridge_topic_, 100, &StereoOdometryNodelet::onOdom, this);
    if (!heading_topic_.empty())
      heading_sub_ = nh.subscribe(heading_topic_, 100, &StereoOdometryNodelet::onHeadingOdom, this);
    NODELET_INFO("StereoOdometry: %s -> %s, key pair renewed below %.0f %% inliers or beyond %.2f m / %.2f rad",
                 odom_frame_.c_str(), base_frame_.c_str(), 100 * params_.vo.key_min_inlier_ratio,
                 params_.vo.key_max_distance, params_.vo.key_max_angle);
    if (!heading_topic_.empty())
      NODELET_INFO("StereoOdometry: the heading from %s (turns more than %.3f rad off the VO's per pair not believed)",
                   heading_topic_.c_str(), params_.trajectory.heading_max_gap);
  }

  void onLeftInfo(const sensor_msgs::CameraInfo::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    left_info_ = m;
  }
  void onRightInfo(const sensor_msgs::CameraInfo::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    right_info_ = m;
  }
  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    if (refusedOdometry(*m, "wheel")) return;
    health_->tick("wheel odometry");
    std::lock_guard<std::mutex> lock(mutex_);
    if (pipeline_) pipeline_->addWheelPose(m->header.stamp.toSec(), poseOf(*m));
  }
  void onHeadingOdom(const nav_msgs::Odometry::ConstPtr& m) {
    if (refusedOdometry(*m, "heading")) return;
    health_->tick("heading odometry");
    std::lock_guard<std::mutex> lock(mutex_);
    if (pipeline_) pipeline_->addHeadingPose(m->header.stamp.toSec(), poseOf(*m));
  }

  bool refusedOdometry(const nav_msgs::Odometry& m, const char* which) {
    const std::string why = vs_nav_common::odometryProblem(m);
    if (!why.empty()) NODELET_WARN_THROTTLE(5.0, "StereoOdometry: %s odometry ignored: %s", which, why.c_str());
    return !why.empty();
  }

  /// /diagnostics: trusted or not, and why; an error that stops the output.
  void state(vs_nav_common::NodeHealth::Status& s) {
    using diagnostic_msgs::DiagnosticStatus;
    std::lock_guard<std::mutex> lock(mutex_);
    s.addf("pair offset", "%.4f s", pair_offset_);
    s.add("trusted", trusted_ ? "yes" : "no");
    s.add("reason", reason_);
    if (!last_complaint_.empty() && (ros::WallTime::now() - last_complaint_time_).toSec() < 5.0)
      s.summary(DiagnosticStatus::ERROR, last_complaint_ + ": nothing published");
    else if (!pipeline_ || !pipeline_->started()) s.summary(DiagnosticStatus::WARN, "no pair yet");
    else if (!trusted_) s.summary(DiagnosticStatus::WARN, "not trusted: " + reason_);
    else s.summary(DiagnosticStatus::OK, "trusted");
  }
  static Pose3 poseOf(const nav_msgs::Odometry& m) {
    Pose3 T;
    tf2::fromMsg(m.pose.pose, T);
    return T;
  }

  // every image, paired or not: a side far apart from the other, twice in a row (once is a
  // stream resuming), is a fault, said
  void onLeft(const sensor_msgs::Image::ConstPtr& m) {
    health_->tick("left image");
    checkApart(m->header.stamp, last_right_, last_left_);
  }
  void onRight(const sensor_msgs::Image::ConstPtr& m) {
    health_->tick("right image");
    checkApart(m->header.stamp, last_left_, last_right_);
  }
  void checkApart(const ros::Time& stamp, const ros::Time& other, ros::Time& mine) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto apart = [&](const ros::Time& t) { return !t.isZero() && std::abs((t - other).toSec()) > 0.5; };
    if (!other.isZero() && apart(stamp) && apart(mine))
      complain("left and right stamps differ (by more than 0.5 s): not a synchronised pair");
    mine = stamp;
  }

  /// An error that stops the output: logged when it is new, then every 5 s while it lasts.
  void complain(const std::string& why) {
    const ros::WallTime now = ros::WallTime::now();
    if (why == last_complaint_ && (now - last_complaint_time_).toSec() < 5.0) return;
    last_complaint_ = why;
    last_complaint_time_ = now;
    NODELET_ERROR("StereoOdometry: %s; nothing published", why.c_str());
  }

  /// The camera from the two camera_infos (rectified: P of both), or why not.
  std::string cameraFromInfo(StereoCamera& c) const {
    if (!left_info_ || !right_info_) return "no camera_info yet on stereo/left/camera_info and stereo/right/camera_info";
    const auto& L = *left_info_;
    const auto& R = *right_info_;
    if (L.width != R.width || L.height != R.height) return "left and right camera_info differ in size";
    return stereoCameraFromProjections(L.P.data(), R.P.data(), static_cast<int>(L.width), static_cast<int>(L.height), c);
  }

  void onPair(const sensor_msgs::Image::ConstPtr& left, const sensor_msgs::Image::ConstPtr& right) {
    health_->tick("pairs");
    std::lock_guard<std::mutex> lock(mutex_);
    const double offset = (right->header.stamp - left->header.stamp).toSec();
    if (std::abs(offset) > max_pair_offset_) return;  // the policy's interval bounds the set, say it of the pair too
    pair_offset_ = offset;
    if (!pipeline_->started()) {
      StereoCamera c;
      const std::string why = cameraFromInfo(c);
      if (!why.empty()) {
        complain(why);
        return;
      }
      geometry_msgs::TransformStamped T;
      try {
        T = tf_->lookupTransform(base_frame_, left->header.frame_id, ros::Time(0));
      } catch (const tf2::TransformException& e) {
        NODELET_WARN_THROTTLE(5.0, "StereoOdometry: no transform %s -> %s yet (%s)", base_frame_.c_str(),
                              left->header.frame_id.c_str(), e.what());
        return;
      }
      const Pose3 T_base_cam = tf2::transformToEigen(T);
      try {
        pipeline_->start(c, T_base_cam);
      } catch (const std::invalid_argument& e) {
        complain(e.what());
        return;
      }
      NODELET_INFO("StereoOdometry: %dx%d, fx %.1f, baseline %.3f m", c.width, c.height, c.fx, c.baseline);
    }
    // toMat checks size, step and data against each other (cv_bridge's toCvShare does not)
    std::string why;
    cv::Mat l = toMat(*left, &why);
    if (l.empty()) return complain("left image: " + why);
    cv::Mat r = toMat(*right, &why);
    if (r.empty()) return complain("right image: " + why);
    if (l.channels() == 3) cv::cvtColor(l, l, cv::COLOR_BGR2GRAY);
    if (r.channels() == 3) cv::cvtColor(r, r, cv::COLOR_BGR2GRAY);
    const double stamp = left->header.stamp.toSec();
    const StereoOdometryPipeline::Output out = pipeline_->process(l, r, stamp);
    const StereoFrame& f = out.frame;
    if (f.refused) {
      complain("pair refused: " + f.reason);
      return;
    }
    const auto& s = out.state;
    if (!f.trusted) NODELET_WARN_THROTTLE(5.0, "StereoOdometry: not trusted: %s", s.reason.c_str());
    if (!heading_topic_.empty() && !s.heading_aided)
      NODELET_WARN_THROTTLE(5.0, "StereoOdometry: heading from the VO alone: %s",
                            !out.fix ? ("no recent pose on " + heading_topic_).c_str()
                            : s.reason.empty() ? "the heading source anchored to the VO's pose"
                                               : s.reason.c_str());
    trusted_ = f.trusted;
    reason_ = f.trusted ? "" : s.reason;
    publish(left->header.stamp, f, s);
  }

  void publish(const ros::Time& stamp, const StereoFrame& f, const StereoTrajectory::State& s) {
    nav_msgs::Odometry o;
    o.header.stamp = stamp;
    o.header.frame_id = odom_frame_;
    o.child_frame_id = base_frame_;
    o.pose.pose = tf2::toMsg(s.T_odom_base);
    o.twist.twist.linear.x = s.twist(0);
    o.twist.twist.linear.y = s.twist(1);
    o.twist.twist.linear.z = s.twist(2);
    o.twist.twist.angular.x = s.twist(3);
    o.twist.twist.angular.y = s.twist(4);
    o.twist.twist.angular.z = s.twist(5);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        o.pose.covariance[static_cast<std::size_t>(6 * i + j)] = s.pose_covariance(i, j);
        o.twist.covariance[static_cast<std::size_t>(6 * i + j)] = s.twist_covariance(i, j);
      }
    odom_pub_.publish(o);
    vs_nav_msgs::StereoOdometryInfo info;
    info.header = o.header;
    info.trusted = f.trusted;
    info.holding = s.holding;
    info.bridged = s.bridged;
    info.new_key = f.new_key;
    info.heading_aided = s.heading_aided;
    info.reason = f.trusted ? "" : s.reason;
    info.key_points = f.features;
    info.circle_matches = f.circle_matches;
    info.inliers = f.inliers;
    info.rms = f.rms;
    info.processing_ms = f.ms;
    info.pair_offset = pair_offset_;
    info_pub_.publish(info);
    if (tf_broadcaster_) {
      geometry_msgs::TransformStamped t = tf2::eigenToTransform(s.T_odom_base);
      t.header = o.header;
      t.child_frame_id = base_frame_;
      tf_broadcaster_->sendTransform(t);
    }
  }

  std::mutex mutex_;
  StereoPipelineParams params_;
  std::unique_ptr<StereoOdometryPipeline> pipeline_;
  std::string odom_frame_, base_frame_, bridge_topic_, heading_topic_;
  std::string last_complaint_;
  bool trusted_ = false;
  std::string reason_;
  std::unique_ptr<vs_nav_common::NodeHealth> health_;
  ros::WallTime last_complaint_time_;
  bool publish_tf_ = false;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  ros::Publisher odom_pub_, info_pub_;
  using PairPolicy = message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::Image>;
  ros::Subscriber left_info_sub_, right_info_sub_, odom_sub_, heading_sub_;
  message_filters::Subscriber<sensor_msgs::Image> left_sub_, right_sub_;
  std::unique_ptr<message_filters::Synchronizer<PairPolicy>> sync_;
  sensor_msgs::CameraInfo::ConstPtr left_info_, right_info_;
  ros::Time last_left_, last_right_;
  double max_pair_offset_ = 0.015;  ///< s: left and right stamps at most this far apart make a pair
  double pair_offset_ = 0.0;        ///< s: right - left stamp of the pair being processed
};

}  // namespace vs_nav_perception

PLUGINLIB_EXPORT_CLASS(vs_nav_perception::StereoOdometryNodelet, nodelet::Nodelet)
