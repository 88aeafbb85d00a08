// Message <-> core conversions of vs_nav_perception (no maths here).
#pragma once

#include <optional>
#include <string>

#include <geometry_msgs/Pose.h>
#include <opencv2/core.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <vs_nav_msgs/Detection.h>
#include <vs_nav_msgs/Target.h>

#include "image_message.h"
#include "vs_nav_perception/detector.h"
#include "vs_nav_perception/rectifier.h"
#include "vs_nav_perception/target.h"

namespace vs_nav_perception {

CameraCalibration toCalibration(const sensor_msgs::CameraInfo& ci);

/// A mono8 (1 channel) or bgr8 (3 channels) message of an 8-bit image.
sensor_msgs::Image toImageMsg(const cv::Mat& image, const std_msgs::Header& h);

/// `poster_size`: the goal's printed width and height (m), when given.
vs_nav_msgs::Detection toMsg(const Detection& d, const Quad& reference_region, const std_msgs::Header& h,
                             const std::string& method, const std::optional<Vec2>& poster_size);
/// `poster_size` receives the goal's printed size (nothing when not given).
Detection fromMsg(const vs_nav_msgs::Detection& m, Quad* reference_region, std::optional<Vec2>* poster_size = nullptr);

vs_nav_msgs::Target toMsg(const TargetOutput& o, const std_msgs::Header& h);

Pose3 toPose3(const geometry_msgs::Pose& p);

/// Draws the corners on a BGR copy of the image: tracked in green, estimated in orange.
cv::Mat overlay(const cv::Mat& image, const TargetOutput& o);

}  // namespace vs_nav_perception
