// The nodelets' shared ROS plumbing (no maths here): private parameters read with their
// errors collected, and the laser's mount in the base frame from tf.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>

#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

/// Reads optional private parameters into their defaults; a value of the wrong type is
/// collected in errors() (naming the parameter) and leaves the default.
class ParamReader {
 public:
  explicit ParamReader(ros::NodeHandle& pnh) : pnh_(pnh) {}
  void num(const char* name, double& v) {
    if (!pnh_.hasParam(name)) return;
    double d;
    int i;
    if (pnh_.getParam(name, d)) v = d;
    else if (pnh_.getParam(name, i)) v = i;
    else err_ << "~" << name << " must be a number; ";
  }
  void integer(const char* name, int& v) {
    double d = v;
    num(name, d);
    if (d != std::floor(d)) err_ << "~" << name << " must be an integer; ";
    else v = static_cast<int>(d);
  }
  std::string errors() const { return err_.str(); }

 private:
  ros::NodeHandle& pnh_;
  std::ostringstream err_;
};

/// The laser's pose in the base frame (static: looked up once per scan frame and cached).
class LaserMount {
 public:
  bool lookup(tf2_ros::Buffer& tf, const std::string& base_frame, const sensor_msgs::LaserScan& scan, double timeout,
              Pose2D& out) {
    if (scan.header.frame_id == base_frame) {
      out = Pose2D{};
      return true;
    }
    if (scan.header.frame_id == frame_ && base_frame == base_) {
      out = pose_;
      return true;
    }
    try {
      const auto T = tf.lookupTransform(base_frame, scan.header.frame_id, ros::Time(0), ros::Duration(timeout));
      pose_ = Pose2D{T.transform.translation.x, T.transform.translation.y, tf2::getYaw(T.transform.rotation)};
      frame_ = scan.header.frame_id;
      base_ = base_frame;
      out = pose_;
      return true;
    } catch (const tf2::TransformException&) {
      return false;
    }
  }

 private:
  std::string frame_, base_;
  Pose2D pose_;
};

}  // namespace vs_nav_obstacles
