#include "sim_conversions.h"

#include <cmath>
#include <cstring>

#include <boost/make_shared.hpp>

namespace vs_nav_sim {

geometry_msgs::Quaternion yawQuat(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

geometry_msgs::TransformStamped transform(const ros::Time& t, const std::string& parent, const std::string& child,
                                          const Eigen::Isometry3d& T) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = t;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.transform.translation.x = T.translation().x();
  m.transform.translation.y = T.translation().y();
  m.transform.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  m.transform.rotation.w = q.w();
  return m;
}

Eigen::Isometry3d planar(const Pose2D& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.x, p.y, 0);
  T.linear() = Eigen::AngleAxisd(p.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

sensor_msgs::CameraInfo cameraInfo(const PinholeIntrinsics& K, const ros::Time& t, const std::string& frame,
                                   double tx, const std::vector<double>& D) {
  sensor_msgs::CameraInfo ci;
  ci.header.stamp = t;
  ci.header.frame_id = frame;
  ci.width = static_cast<uint32_t>(K.width);
  ci.height = static_cast<uint32_t>(K.height);
  ci.distortion_model = "plumb_bob";
  ci.D = D;
  ci.K = {K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1};
  ci.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  ci.P = {K.fx, 0, K.cx, tx, 0, K.fy, K.cy, 0, 0, 0, 1, 0};
  return ci;
}

sensor_msgs::ImagePtr toImage(const cv::Mat& m, const ros::Time& t, const std::string& frame) {
  auto img = boost::make_shared<sensor_msgs::Image>();
  img->header.stamp = t;
  img->header.frame_id = frame;
  img->height = static_cast<uint32_t>(m.rows);
  img->width = static_cast<uint32_t>(m.cols);
  img->encoding = m.channels() == 1 ? "mono8" : "bgr8";
  img->is_bigendian = 0;
  img->step = static_cast<uint32_t>(m.cols * m.elemSize());
  img->data.resize(img->step * img->height);
  for (int r = 0; r < m.rows; ++r) std::memcpy(&img->data[r * img->step], m.ptr(r), img->step);
  return img;
}

}  // namespace vs_nav_sim
