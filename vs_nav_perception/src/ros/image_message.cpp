#include "image_message.h"

#include <cstring>

#include <opencv2/imgproc.hpp>

namespace vs_nav_perception {

cv::Mat toMat(const sensor_msgs::Image& img, std::string* why) {
  int type;
  bool rgb = false;
  if (img.encoding == "mono8") type = CV_8UC1;
  else if (img.encoding == "bgr8") type = CV_8UC3;
  else if (img.encoding == "rgb8") type = CV_8UC3, rgb = true;
  else {
    if (why) *why = "unsupported encoding '" + img.encoding + "' (mono8, rgb8 or bgr8)";
    return cv::Mat();
  }
  // in size_t: step x height overflows 32 bits for a 64k x 64k header over a few bytes
  const std::size_t row = img.width * static_cast<std::size_t>(CV_ELEM_SIZE(type));
  const std::size_t step = img.step, rows = img.height;
  constexpr uint32_t kMaxSide = 1u << 15;  // cv::Mat's sides are int; no camera is wider
  if (img.width == 0 || img.height == 0 || img.width > kMaxSide || img.height > kMaxSide || step < row ||
      img.data.size() / step < rows) {
    if (why)
      *why = "malformed image (" + std::to_string(img.width) + "x" + std::to_string(img.height) + ", step " +
             std::to_string(img.step) + ", " + std::to_string(img.data.size()) + " bytes of data)";
    return cv::Mat();
  }
  cv::Mat m(static_cast<int>(img.height), static_cast<int>(img.width), type);
  for (std::size_t r = 0; r < rows; ++r) std::memcpy(m.ptr(static_cast<int>(r)), &img.data[r * step], row);
  if (rgb) cv::cvtColor(m, m, cv::COLOR_RGB2BGR);
  return m;
}

}  // namespace vs_nav_perception
