// vs_nav_obstacles/LaserObstacles: /scan -> /obstacles + /obstacles/markers.
// Parameters, conversions and publishing only; the maths is in the core library.
#include <memory>
#include <mutex>
#include <sstream>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <vs_nav_common/ros/node_health.h>
#include "conversions.h"
#include "ros_helpers.h"

namespace vs_nav_obstacles {

class LaserObstaclesNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    ExtractorParams p;
    ParamReader r(pnh);
    auto num = [&](const char* name, double& v) { r.read(name, v); };
    num("isolated_jump", p.isolated_jump);
    num("sef_threshold", p.sef_threshold);
    double min_points = p.min_cluster_points;
    num("min_cluster_points", min_points);
    p.min_cluster_points = static_cast<int>(min_points);
    num("merge/angle_threshold", p.merge.angle_threshold);
    num("merge/small_distance", p.merge.small_distance);
    num("merge/large_distance", p.merge.large_distance);
    num("split_threshold", p.split_threshold);
    num("convex_threshold", p.convex_threshold);
    num("bridge_ratio", p.bridge_ratio);
    num("knot_spacing", p.knot_spacing);
    pnh.param("refine_segments", p.refine_segments, p.refine_segments);
    num("envelope/d0", style_.d0);
    num("envelope/d_plus", style_.d_plus);
    double samples = style_.curve_samples;
    num("curve_samples", samples);
    style_.curve_samples = static_cast<int>(samples);
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    num("transform_timeout", tf_timeout_);
    std::string errors = r.errors() + validate(p);
    if (!(style_.d0 > 0) || !(style_.d_plus > style_.d0)) errors += "need 0 < envelope/d0 < envelope/d_plus; ";
    if (style_.curve_samples < 1 || style_.curve_samples > 100) errors += "curve_samples must be in 1..100; ";
    if (!(tf_timeout_ >= 0)) errors += "transform_timeout must be >= 0 s; ";
    health_ = std::make_unique<vs_nav_common::NodeHealth>(nh, pnh, getName());
    if (!errors.empty()) {
      NODELET_FATAL("LaserObstacles: bad parameters, not started: %s", errors.c_str());
      problem_ = "bad parameters, not started: " + errors;
      health_->setState([this](vs_nav_common::NodeHealth::Status& s) {
        s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, problem_);
      });
      return;  // nothing subscribed: no garbage published
    }
    health_->addInput("scan", 0.5);
    health_->setState([this](vs_nav_common::NodeHealth::Status& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      s.add("obstacles", obstacles_);
      if (!problem_.empty()) s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, problem_ + ": no obstacles published");
      else s.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%d obstacles", obstacles_);
    });
    extractor_ = std::make_unique<ObstacleExtractor>(p);
    tf_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
    obstacles_pub_ = nh.advertise<vs_nav_msgs::ObstacleArray>("obstacles", 5);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("obstacles/markers", 5);
    scan_sub_ = nh.subscribe("scan", 5, &LaserObstaclesNodelet::onScan, this);
    NODELET_INFO("LaserObstacles: SEF %.2f m, split %.3f m, convex %.3f m, envelopes %.2f / %.2f m, frame %s",
                 p.sef_threshold, p.split_threshold, p.convex_threshold, style_.d0, style_.d_plus, base_frame_.c_str());
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& scan) {
    health_->tick("scan");
    std::lock_guard<std::mutex> lock(mutex_);
    std_msgs::Header header = scan->header;
    header.frame_id = base_frame_;
    LaserMounting mount;
    std::string why;
    if (!mount_.lookup(*tf_, base_frame_, *scan, tf_timeout_, mount, &why)) {
      publishEmpty(header, "scan in frame '" + scan->header.frame_id + "': " + why);
      return;
    }
    const Extraction ex = extractor_->extract(upright(toScanInput(*scan), mount), mount.pose);
    if (ex.status != ScanStatus::kOk) {
      publishEmpty(header, statusText(ex.status, ex.message));
      return;
    }
    problem_.clear();
    obstacles_ = static_cast<int>(ex.obstacles.size());
    auto msg = toMsg(ex, header, style_.curve_samples);
    msg.sensor_origin.x = mount.pose.x;
    msg.sensor_origin.y = mount.pose.y;
    obstacles_pub_.publish(msg);
    if (markers_pub_.getNumSubscribers() > 0) markers_pub_.publish(toMarkers(ex, header, style_));
  }

  void publishEmpty(const std_msgs::Header& header, const std::string& why) {
    NODELET_WARN_THROTTLE(2.0, "LaserObstacles: %s: publishing no obstacles", why.c_str());
    problem_ = why;
    obstacles_ = 0;
    vs_nav_msgs::ObstacleArray empty;
    empty.header = header;
    empty.status = why;
    obstacles_pub_.publish(empty);
    if (markers_pub_.getNumSubscribers() > 0) markers_pub_.publish(toMarkers(Extraction{}, header, style_));
  }

  std::mutex mutex_;
  std::unique_ptr<ObstacleExtractor> extractor_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher obstacles_pub_, markers_pub_;
  ros::Subscriber scan_sub_;
  MarkerStyle style_;
  std::string base_frame_ = "base_link";
  double tf_timeout_ = 0.1;
  LaserMount mount_;
  std::string problem_;  ///< why the last scan gave no obstacles ("" = it did)
  int obstacles_ = 0;
  std::unique_ptr<vs_nav_common::NodeHealth> health_;
};

}  // namespace vs_nav_obstacles

PLUGINLIB_EXPORT_CLASS(vs_nav_obstacles::LaserObstaclesNodelet, nodelet::Nodelet)
