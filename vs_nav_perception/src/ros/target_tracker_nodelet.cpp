// vs_nav_perception/TargetTracker: owns the target's state. ESM-tracks the poster from each
// detection, estimates it from odometry while it is out of view (with its doubt, from the
// odometry's covariance), checks or measures the poster's size, asks the detector for help
// (detector/request: the core decides when), and publishes vs_nav_msgs/Target on `target`
// and an overlay.
#include <deque>
#include <memory>
#include <mutex>

#include <nav_msgs/Odometry.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <tf2_eigen/tf2_eigen.h>
#include <vs_nav_common/clock_jump.h>
#include <vs_nav_common/ros/node_health.h>
#include <vs_nav_common/ros/odometry_check.h>
#include <vs_nav_msgs/GoalReferenceStatus.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "conversions.h"
#include "image_subscriber.h"
#include "vs_nav_common/ros/param_reader.h"
#include "vs_nav_perception/target_parameters.h"

namespace vs_nav_perception {

class TargetTrackerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    vs_nav_common::ParamReader p(pnh);
    forEachParameter(params_, [&p](const char* key, auto& value) { p.read(key, value); });
    auto& e = params_.estimator;
    const std::string plane_from = p.text("estimation/plane_from", "motion");
    if (plane_from == "motion") e.plane_from = PlaneFrom::kMotion;
    else if (plane_from == "decomposition") e.plane_from = PlaneFrom::kDecomposition;
    else p.error("~estimation/plane_from must be motion or decomposition (got '" + plane_from + "')");
    const std::string method = p.text("estimation/method", "auto");
    if (method == "auto") params_.estimation = EstimationMethod::kPosterModel;
    else if (method == "homography") params_.estimation = EstimationMethod::kHomography;
    else if (method == "known_target")
      p.error("~estimation/method known_target is now auto: the poster's size comes with the goal (the detector's "
              "~poster_size), is checked against the size measured from the motion, and is measured when not given");
    else p.error("~estimation/method must be auto or homography (got '" + method + "')");
    odom_topic_ = p.text("odom_topic", "odom");
    base_frame_ = p.text("base_frame", "base_link");
    max_odom_age_ = p.num("max_odom_age", 0.2);
    camera_rectified_ = p.flag("camera_rectified", false);
    if (pnh.hasParam("request_period") || pnh.hasParam("estimation/target_width"))
      p.error("~request_period and ~estimation/target_width, target_height are gone: the detection's rate is "
              "~blind_detection_period's, the poster's size comes with the goal");
    std::string errors = p.errors() + validate(params_);
    if (!(max_odom_age_ > 0)) errors += "~max_odom_age must be > 0 s; ";
    ros::NodeHandle& nh = getNodeHandle();
    health_ = std::make_unique<vs_nav_common::NodeHealth>(nh, pnh, getName());
    if (!errors.empty()) {
      NODELET_FATAL("TargetTracker: bad parameters, not started: %s", errors.c_str());
      {
        std::lock_guard<std::mutex> lock(mutex_);
        start_problem_ = "bad parameters, not started: " + errors;
      }
      health_->setState([this](vs_nav_common::NodeHealth::Status& s) {
        std::lock_guard<std::mutex> lock(mutex_);
        s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, start_problem_);
      });
      return;
    }
    health_->addInput("camera image", 1.0);
    health_->addInput("camera_info", 1.0);
    health_->addInput("odometry", max_odom_age_);
    health_->addInput("detection", 0.0);
    health_->setState([this](vs_nav_common::NodeHealth::Status& s) { state(s); });
    tf_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
    target_pub_ = nh.advertise<vs_nav_msgs::Target>("target", 5);
    overlay_pub_ = nh.advertise<sensor_msgs::Image>("target/overlay", 2);
    request_pub_ = nh.advertise<std_msgs::Empty>("detector/request", 2);
    info_sub_ = nh.subscribe("camera/camera_info", 1, &TargetTrackerNodelet::onInfo, this);
    detection_sub_ = nh.subscribe("detection", 5, &TargetTrackerNodelet::onDetection, this);
    odom_sub_ = nh.subscribe(odom_topic_, 50, &TargetTrackerNodelet::onOdom, this);
    image_transport_ = std::make_unique<image_transport::ImageTransport>(nh);
    std::string no_images;
    image_sub_ = subscribeImage(*image_transport_, nh, pnh, "camera/image_raw", 2, &TargetTrackerNodelet::onImage, this,
                                &no_images);
    if (!no_images.empty()) {
      NODELET_FATAL("TargetTracker: %s", no_images.c_str());
      std::lock_guard<std::mutex> lock(mutex_);
      start_problem_ = "no camera (" + no_images + ")";
    }
    reference_sub_ = nh.subscribe("landmark/reference_image", 1, &TargetTrackerNodelet::onReference, this);
    goal_status_sub_ = nh.subscribe("landmark/goal_status", 5, &TargetTrackerNodelet::onGoalStatus, this);
    NODELET_INFO("TargetTracker: estimation by %s from %s", method.c_str(), odom_topic_.c_str());
  }

  /// /diagnostics: the target's status and why.
  void state(vs_nav_common::NodeHealth::Status& s) {
    using diagnostic_msgs::DiagnosticStatus;
    std::lock_guard<std::mutex> lock(mutex_);
    s.add("goal", goal_id_);
    s.add("camera", rectifier_ ? rectifier_->describe() : camera_problem_.empty() ? "no camera_info yet" : camera_problem_);
    s.add("target", toString(last_status_));
    s.add("reason", last_reason_);
    if (!start_problem_.empty()) s.summary(DiagnosticStatus::ERROR, start_problem_);
    else if (!rectifier_ && !camera_problem_.empty()) s.summary(DiagnosticStatus::ERROR, "camera_info refused: " + camera_problem_);
    else if (!manager_) s.summary(DiagnosticStatus::OK, "waiting for the first detection");
    else s.summaryf(DiagnosticStatus::OK, "%s%s%s", toString(last_status_), last_reason_.empty() ? "" : ": ", last_reason_.c_str());
  }

  void onInfo(const sensor_msgs::CameraInfo::ConstPtr& m) {
    health_->tick("camera_info");
    std::lock_guard<std::mutex> lock(mutex_);
    const auto before = rectifier_;
    rectifier_ = updateRectifier(rectifier_, toCalibration(*m), camera_rectified_, &camera_problem_);
    if (!rectifier_) {
      NODELET_ERROR_THROTTLE(10.0, "TargetTracker: camera_info refused, no tracking: %s", camera_problem_.c_str());
      return;
    }
    if (rectifier_ != before && manager_) manager_->setIntrinsics(rectifier_->intrinsics());
  }

  /// the detector's reference image (latched): anchors the template in the final approach
  void onReference(const sensor_msgs::Image::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    const cv::Mat ref = toMat(*m, &why);
    if (ref.empty()) {
      NODELET_WARN("TargetTracker: reference image refused: %s", why.c_str());
      return;
    }
    reference_ = toGray(ref);
    if (manager_) manager_->setReference(reference_);
  }

  /// a goal's reference accepted by the detector: a new poster, tracked afresh
  void onGoalStatus(const vs_nav_msgs::GoalReferenceStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!m->accepted || m->goal_id == goal_id_) return;
    goal_id_ = m->goal_id;
    manager_.reset();
    NODELET_INFO("TargetTracker: goal %u: a new reference, tracking afresh", goal_id_);
  }

  void onDetection(const vs_nav_msgs::Detection::ConstPtr& m) {
    health_->tick("detection");
    std::lock_guard<std::mutex> lock(mutex_);
    if (m->goal_id != goal_id_) return;  // another goal's reference
    Quad region;
    std::optional<Vec2> size;
    const Detection d = fromMsg(*m, &region, &size);
    if (!manager_) {
      try {
        manager_ = std::make_unique<TargetManager>(region, params_, size);
      } catch (const std::invalid_argument& e) {
        NODELET_WARN_THROTTLE(5.0, "TargetTracker: detection with an unusable goal ignored: %s", e.what());
        return;
      }
      if (rectifier_) manager_->setIntrinsics(rectifier_->intrinsics());
      if (!reference_.empty()) manager_->setReference(reference_);
      if (size) NODELET_INFO("TargetTracker: the goal gives the poster's size, %.3f x %.3f m", size->x(), size->y());
      else NODELET_INFO("TargetTracker: the goal gives no poster size: it is measured from the motion");
    }
    manager_->onDetection(d, m->header.stamp.toSec());
  }

  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    const std::string why = vs_nav_common::odometryProblem(*m);
    if (!why.empty()) {
      NODELET_WARN_THROTTLE(5.0, "TargetTracker: odometry ignored: %s", why.c_str());
      return;
    }
    health_->tick("odometry");
    std::lock_guard<std::mutex> lock(mutex_);
    const OdometrySample o{toPose3(m->pose.pose), m->twist.twist.linear.x, m->twist.twist.angular.z, varianceOf(*m)};
    if (!o.T_odom_base.matrix().allFinite()) {
      NODELET_WARN_THROTTLE(5.0, "TargetTracker: non-finite odometry ignored");
      return;
    }
    if (!odom_.add(m->header.stamp.toSec(), o)) {
      NODELET_WARN_THROTTLE(5.0, "TargetTracker: the odometry went back in time (a reset, a bag looping): starting again");
      odom_.clear();
      odom_.add(m->header.stamp.toSec(), o);
    }
  }

  /// The odometry's variances (x/y, yaw) from its covariance; nothing when it gives none.
  static std::optional<OdometryVariance> varianceOf(const nav_msgs::Odometry& o) {
    const auto& c = o.pose.covariance;
    const double xy = 0.5 * (c[0] + c[7]), yaw = c[35];
    if (!(xy > 0) || !(yaw > 0) || !(xy < 1e3) || !(yaw < 1e3)) return std::nullopt;  // unset, or "not estimated"
    return OdometryVariance{xy, yaw};
  }

  /// The camera's pose in odom at `stamp`: the odometry message nearest in time (within
  /// max_odom_age) composed with the static base -> camera transform; `var` the odometry's
  /// variances then.
  std::optional<Pose3> cameraPose(const ros::Time& stamp, const std::string& camera_frame,
                                  std::optional<OdometryVariance>* var) {
    if (!T_base_cam_) {
      try {
        const auto tf = tf_->lookupTransform(base_frame_, camera_frame, ros::Time(0), ros::Duration(0.05));
        T_base_cam_ = tf2::transformToEigen(tf.transform);
      } catch (const tf2::TransformException& e) {
        NODELET_WARN_THROTTLE(5.0, "TargetTracker: no transform %s -> %s: %s", base_frame_.c_str(),
                              camera_frame.c_str(), e.what());
        return std::nullopt;
      }
    }
    const auto T = odometryAt(odom_, stamp.toSec(), 2 * max_odom_age_, max_odom_age_, var);
    if (!T) return std::nullopt;
    return *T * *T_base_cam_;
  }

  void onImage(const sensor_msgs::Image::ConstPtr& m) {
    health_->tick("camera image");
    std::lock_guard<std::mutex> lock(mutex_);
    // use_sim_time and the clock gone back (a bag looping): the buffered frames, odometry and
    // estimate are of another time; tracking starts afresh from the next detection
    const double back = clock_.update(ros::Time::now().toSec());
    if (back > 0) {
      NODELET_WARN("TargetTracker: the clock jumped back %.1f s (a bag looping, a simulator restarted): "
                   "tracking afresh", back);
      manager_.reset();
      odom_.clear();
    }
    std::string why;
    cv::Mat frame = toMat(*m, &why);
    if (!rectifier_) {
      why = camera_problem_.empty() ? "no camera_info yet" : camera_problem_;
      frame = cv::Mat();
    } else if (!frame.empty()) {
      try {
        frame = rectifier_->rectify(frame);
      } catch (const std::invalid_argument& e) {
        why = e.what();
        frame = cv::Mat();
      }
    }
    if (frame.empty()) {
      NODELET_WARN_THROTTLE(2.0, "TargetTracker: image skipped: %s", why.c_str());
      return;
    }
    TargetOutput out;
    if (!manager_) {
      out.reason = "waiting for the first detection";
      out.request_detection = true;
    } else {
      const cv::Mat gray = toGray(frame);
      std::optional<OdometryVariance> var;
      const auto T = cameraPose(m->header.stamp, m->header.frame_id, &var);
      out = manager_->onFrame(gray, m->header.stamp.toSec(), T, var);
    }
    for (const auto& e : out.events) NODELET_WARN("TargetTracker: %s", e.c_str());
    std_msgs::Header h = m->header;
    auto target = toMsg(out, h);
    target.goal_id = goal_id_;
    target_pub_.publish(target);
    if (out.status != last_status_) {
      NODELET_INFO("TargetTracker: %s%s%s", toString(out.status), out.reason.empty() ? "" : ": ", out.reason.c_str());
      last_status_ = out.status;
    }
    last_reason_ = out.reason;
    if (out.request_detection) request_pub_.publish(std_msgs::Empty());
    if (overlay_pub_.getNumSubscribers() > 0) {
      const cv::Mat o = overlay(frame, out);
      overlay_pub_.publish(toImageMsg(o, h));
    }
  }

  TargetParams params_;
  std::unique_ptr<TargetManager> manager_;
  vs_nav_common::ClockJump clock_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::optional<Pose3> T_base_cam_;
  OdometryHistory odom_{200};
  ros::Publisher target_pub_, overlay_pub_, request_pub_;
  std::unique_ptr<image_transport::ImageTransport> image_transport_;
  image_transport::Subscriber image_sub_;
  ros::Subscriber info_sub_, detection_sub_, odom_sub_, reference_sub_, goal_status_sub_;
  std::uint32_t goal_id_ = 0;  ///< the goal whose poster is tracked (0: the launch's reference)
  cv::Mat reference_;
  std::mutex mutex_;
  std::shared_ptr<const Rectifier> rectifier_;  ///< from camera_info (null: none usable yet)
  std::string camera_problem_;                 ///< why the last camera_info was refused
  bool camera_rectified_ = false;              ///< the camera topic is image_rect (P used as it comes)
  std::string odom_topic_, base_frame_;
  double max_odom_age_ = 0.2;
  TargetStatus last_status_ = TargetStatus::kLost;
  std::string last_reason_, start_problem_;
  std::unique_ptr<vs_nav_common::NodeHealth> health_;
};

}  // namespace vs_nav_perception

PLUGINLIB_EXPORT_CLASS(vs_nav_perception::TargetTrackerNodelet, nodelet::Nodelet)
