// stereo_odometry_offline --bag IN.bag --out TRAJ.tum [options] (--help): the StereoOdometry
// nodelet's core over a bag's stereo pairs, in the TUM format evo and the other trajectory
// tools read; the bag's ground truth and wheel odometry can be written beside it.
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <vector>
#include <string>

#include <cv_bridge/cv_bridge.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include "vs_nav_common/cli.h"
#include "vs_nav_perception/stereo_pipeline.h"

using namespace vs_nav_perception;
namespace cli = vs_nav_common::cli;

namespace {

std::string infoTopic(const std::string& image_topic) {
  const auto slash = image_topic.rfind('/');
  return (slash == std::string::npos ? std::string() : image_topic.substr(0, slash)) + "/camera_info";
}

void writeTum(std::ofstream& f, double t, const Pose3& T) {
  const Eigen::Quaterniond q(T.linear());
  f << std::fixed << std::setprecision(9) << t << std::setprecision(6) << ' ' << T.translation().x() << ' '
    << T.translation().y() << ' ' << T.translation().z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w()
    << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  std::string bag_file, out_file, gt_file, wheel_file, info_file;
  std::string left_topic = "/stereo/left/image_raw", right_topic = "/stereo/right/image_raw";
  std::string gt_topic = "/ground_truth/odom", wheel_topic = "/odom", base_frame = "base_link", bridge_topic = "/odom";
  std::string heading_topic, config_file;
  cli::Command cmd("stereo_odometry_offline", "--bag IN.bag --out TRAJ.tum [options]",
                   "The stereo odometry of the StereoOdometry nodelet (the same core and parameters) over the stereo pairs\n"
                   "of a bag, written in the TUM format (t tx ty tz qx qy qz qw, base_link in the VO's odometry frame).");
  cmd.add()("bag", cli::po::value(&bag_file)->required(), "the bag")
      ("config", cli::po::value(&config_file), "the nodelet's parameters (vs_nav_perception/config/stereo_odometry.yaml's form); default: its defaults")
      ("out", cli::po::value(&out_file)->required(), "the trajectory, TUM")
      ("left", cli::po::value(&left_topic)->default_value(left_topic), "left image topic (and its camera_info beside)")
      ("right", cli::po::value(&right_topic)->default_value(right_topic), "right image topic (and its camera_info beside)")
      ("base-frame", cli::po::value(&base_frame)->default_value(base_frame), "the left camera's mounting comes from the bag's /tf_static")
      ("ground-truth", cli::po::value(&gt_file), "also write --gt-topic in TUM to this file")
      ("gt-topic", cli::po::value(&gt_topic)->default_value(gt_topic), "")
      ("wheel", cli::po::value(&wheel_file), "also write --wheel-topic in TUM to this file")
      ("wheel-topic", cli::po::value(&wheel_topic)->default_value(wheel_topic), "")
      ("bridge-topic", cli::po::value(&bridge_topic)->default_value(bridge_topic), "untrusted pairs are bridged by this wheel odometry (the nodelet's ~bridge_odom_topic); \"\" = none")
      ("heading-topic", cli::po::value(&heading_topic), "the heading of this odometry (the laser odometry's /laser_odom) is the trajectory's (~heading_odom_topic)")
      ("info", cli::po::value(&info_file), "a CSV line per pair: stamp, trusted, key points, circles, inliers, rms, ms, reason");
  cmd.parse(argc, argv);
  StereoPipelineParams params;
  if (!config_file.empty()) {
    const std::string bad = loadStereoConfig(config_file, params);
    if (!bad.empty()) {
      std::fprintf(stderr, "stereo_odometry_offline: %s\n", bad.c_str());
      return 2;
    }
  }
  params.bridge = !bridge_topic.empty();
  params.heading = !heading_topic.empty();
  std::unique_ptr<StereoOdometryPipeline> pipeline;
  try {
    pipeline = std::make_unique<StereoOdometryPipeline>(params);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "stereo_odometry_offline: %s\n", e.what());
    return 2;
  }

  rosbag::Bag bag;
  try {
    bag.open(bag_file, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    std::fprintf(stderr, "stereo_odometry_offline: cannot open %s: %s\n", bag_file.c_str(), e.what());
    return 1;
  }
  const std::string left_info_topic = infoTopic(left_topic), right_info_topic = infoTopic(right_topic);
  // the camera and its mounting first
  sensor_msgs::CameraInfo::ConstPtr left_info, right_info;
  tf2::BufferCore tf(ros::Duration(1e6));
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery({left_info_topic, right_info_topic, "/tf_static"}))) {
    if (m.getTopic() == left_info_topic && !left_info) left_info = m.instantiate<sensor_msgs::CameraInfo>();
    else if (m.getTopic() == right_info_topic && !right_info) right_info = m.instantiate<sensor_msgs::CameraInfo>();
    else if (m.getTopic() == "/tf_static")
      if (const auto t = m.instantiate<tf2_msgs::TFMessage>())
        for (const auto& x : t->transforms) tf.setTransform(x, "bag", true);
  }
  if (!left_info || !right_info) {
    std::fprintf(stderr, "stereo_odometry_offline: no %s / %s in the bag\n", left_info_topic.c_str(), right_info_topic.c_str());
    return 1;
  }
  StereoCamera cam;
  const std::string bad = stereoCameraFromProjections(left_info->P.data(), right_info->P.data(),
                                                      static_cast<int>(left_info->width),
                                                      static_cast<int>(left_info->height), cam);
  if (!bad.empty()) {
    std::fprintf(stderr, "stereo_odometry_offline: bad camera_info: %s\n", bad.c_str());
    return 1;
  }
  Pose3 T_base_cam;
  try {
    T_base_cam = tf2::transformToEigen(tf.lookupTransform(base_frame, left_info->header.frame_id, ros::Time(0)));
  } catch (const tf2::TransformException& e) {
    std::fprintf(stderr, "stereo_odometry_offline: no %s -> %s in the bag's /tf_static: %s\n", base_frame.c_str(),
                 left_info->header.frame_id.c_str(), e.what());
    return 1;
  }

  try {
    pipeline->start(cam, T_base_cam);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "stereo_odometry_offline: %s\n", e.what());
    return 1;
  }
  std::ofstream out(out_file), gt, wheel, info;
  if (!out) {
    std::fprintf(stderr, "stereo_odometry_offline: cannot write %s\n", out_file.c_str());
    return 1;
  }
  if (!gt_file.empty()) gt.open(gt_file);
  if (!wheel_file.empty()) wheel.open(wheel_file);
  if (!info_file.empty()) {
    info.open(info_file);
    info << "stamp,trusted,key_points,circle_matches,inliers,rms,ms,reason\n";
  }
  std::map<ros::Time, sensor_msgs::Image::ConstPtr> lefts, rights;
  int pairs = 0, untrusted = 0, refused = 0, heading_aided = 0;
  auto process = [&](const sensor_msgs::Image::ConstPtr& l, const sensor_msgs::Image::ConstPtr& r) {
    cv_bridge::CvImageConstPtr a, b;
    try {
      a = cv_bridge::toCvShare(l, sensor_msgs::image_encodings::MONO8);
      b = cv_bridge::toCvShare(r, sensor_msgs::image_encodings::MONO8);
    } catch (const cv_bridge::Exception& e) {
      ++refused;
      return;
    }
    const double t = l->header.stamp.toSec();
    const auto result = pipeline->process(a->image, b->image, t);
    const StereoFrame& f = result.frame;
    if (f.refused) {
      ++refused;
      std::fprintf(stderr, "stereo_odometry_offline: pair at %.3f refused: %s\n", t, f.reason.c_str());
      return;
    }
    const auto& s = result.state;
    heading_aided += s.heading_aided;
    ++pairs;
    untrusted += !f.trusted;
    writeTum(out, t, s.T_odom_base);
    if (info)
      info << std::fixed << std::setprecision(6) << t << ',' << f.trusted << ',' << f.features << ',' << f.circle_matches
           << ',' << f.inliers << ',' << f.rms << ',' << f.ms << ",\"" << s.reason << "\"\n";
  };
  auto poseOf = [](const nav_msgs::Odometry& o) {
    Eigen::Isometry3d T;
    tf2::fromMsg(o.pose.pose, T);
    return T;
  };
  auto odomToTum = [&](std::ofstream& f, const nav_msgs::Odometry& o) { writeTum(f, o.header.stamp.toSec(), poseOf(o)); };
  auto addTo = [&](bool wheel_pose, const rosbag::MessageInstance& m) {
    if (const auto o = m.instantiate<nav_msgs::Odometry>()) {
      if (wheel_pose) pipeline->addWheelPose(o->header.stamp.toSec(), poseOf(*o));
      else pipeline->addHeadingPose(o->header.stamp.toSec(), poseOf(*o));
    }
  };
  std::vector<std::string> topics{left_topic, right_topic, gt_topic, wheel_topic};
  if (!bridge_topic.empty()) topics.push_back(bridge_topic);
  if (!heading_topic.empty()) topics.push_back(heading_topic);
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery(topics))) {
    if (!heading_topic.empty() && m.getTopic() == heading_topic) addTo(false, m);
    if (m.getTopic() == bridge_topic) addTo(true, m);
    if (m.getTopic() == gt_topic) {
      if (gt)
        if (const auto o = m.instantiate<nav_msgs::Odometry>()) odomToTum(gt, *o);
      continue;
    }
    if (m.getTopic() == wheel_topic || m.getTopic() == bridge_topic) {
      if (wheel && m.getTopic() == wheel_topic)
        if (const auto o = m.instantiate<nav_msgs::Odometry>()) odomToTum(wheel, *o);
      continue;
    }
    const auto im = m.instantiate<sensor_msgs::Image>();
    if (!im) continue;
    auto& mine = m.getTopic() == left_topic ? lefts : rights;
    auto& other = m.getTopic() == left_topic ? rights : lefts;
    const auto it = other.find(im->header.stamp);
    if (it == other.end()) {
      mine[im->header.stamp] = im;
      continue;
    }
    const auto l = m.getTopic() == left_topic ? im : it->second;
    const auto r = m.getTopic() == left_topic ? it->second : im;
    // older unpaired images will never be paired
    other.erase(other.begin(), std::next(it));
    mine.erase(mine.begin(), mine.lower_bound(im->header.stamp));
    process(l, r);
  }
  std::printf("stereo_odometry_offline: %d pairs (%d not trusted, %d refused, %zu unpaired images) -> %s\n", pairs,
              untrusted, refused, lefts.size() + rights.size(), out_file.c_str());
  if (!heading_topic.empty())
    std::printf("stereo_odometry_offline: %d of %d pairs with the heading of %s\n", heading_aided, pairs,
                heading_topic.c_str());
  return pairs > 0 ? 0 : 1;
}
