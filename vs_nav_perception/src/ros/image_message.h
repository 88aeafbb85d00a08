// A sensor_msgs/Image as an OpenCV image, its size, step and data checked against each other
// (cv_bridge's toCvShare trusts them): every nodelet reading images, the stereo one too.
#pragma once

#include <string>

#include <opencv2/core.hpp>
#include <sensor_msgs/Image.h>

namespace vs_nav_perception {

/// An 8-bit grey (mono8) or BGR (rgb8, bgr8) copy of the image; empty with `why` for any
/// other encoding or a malformed message.
cv::Mat toMat(const sensor_msgs::Image& img, std::string* why);

}  // namespace vs_nav_perception
