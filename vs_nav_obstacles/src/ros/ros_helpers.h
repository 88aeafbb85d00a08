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

#include <Eigen/Geometry>

#include "vs_nav_common/ros/param_reader.h"
#include "vs_nav_obstacles/laser_mounting.h"
#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

using vs_nav_common::ParamReader;

/// The laser's mounting in the base frame from tf (static: looked up once per scan frame and
/// cached): its full 3-D rotation (an upside-down laser turned back, a tilted one refused).
class LaserMount {
 public:
  /// false: no transform (`why` says so) or a mounting vs_nav cannot use (`out.error`)
  bool lookup(tf2_ros::Buffer& tf, const std::string& base_frame, const sensor_msgs::LaserScan& scan, double timeout,
              LaserMounting& out, std::string* why = nullptr) {
    if (scan.header.frame_id == base_frame) {
      out = laserMounting(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
      return true;
    }
    if (scan.header.frame_id == frame_ && base_frame == base_) {
      out = mounting_;
      if (!out.ok && why) *why = out.error;
      return out.ok;
    }
    try {
      const auto T = tf.lookupTransform(base_frame, scan.header.frame_id, ros::Time(0), ros::Duration(timeout));
      const auto& q = T.transform.rotation;
      const Eigen::Matrix3d R = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
      const auto& p = T.transform.translation;
      mounting_ = laserMounting(R, Eigen::Vector3d(p.x, p.y, p.z));
      frame_ = scan.header.frame_id;
      base_ = base_frame;
      out = mounting_;
      if (!out.ok && why) *why = out.error;
      return out.ok;
    } catch (const tf2::TransformException&) {
      if (why) *why = "no transform from '" + scan.header.frame_id + "' to '" + base_frame + "'";
      return false;
    }
  }

 private:
  std::string frame_, base_;
  LaserMounting mounting_;
};

}  // namespace vs_nav_obstacles
