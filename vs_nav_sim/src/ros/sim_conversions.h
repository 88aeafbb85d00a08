// The simulator node's conversions to ROS messages.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <opencv2/core.hpp>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "vs_nav_sim/camera.h"

namespace vs_nav_sim {

geometry_msgs::Quaternion yawQuat(double yaw);
geometry_msgs::TransformStamped transform(const ros::Time& t, const std::string& parent, const std::string& child,
                                          const Eigen::Isometry3d& T);
Eigen::Isometry3d planar(const Pose2D& p);
/// `tx`: P[3] (-fx * baseline for a right view); `D`: plumb_bob coefficients (the image's
/// lens; zeros for a pinhole view).
sensor_msgs::CameraInfo cameraInfo(const PinholeIntrinsics& K, const ros::Time& t, const std::string& frame,
                                   double tx = 0.0, const std::vector<double>& D = {0, 0, 0, 0, 0});
/// mono8 or bgr8 by the channels.
sensor_msgs::ImagePtr toImage(const cv::Mat& m, const ros::Time& t, const std::string& frame);

}  // namespace vs_nav_sim
