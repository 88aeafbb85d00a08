// JPEG / PNG coding of camera images as compressed_image_transport writes them (its
// CompressedImage.format strings), for the "compressed" transport Debian does not package.
// No ROS.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace vs_nav_perception {

struct EncodedImage {
  std::string format;  ///< e.g. "bgr8; jpeg compressed bgr8", "mono8; png compressed mono8"
  std::vector<std::uint8_t> data;
};

struct ImageCoding {
  std::string codec = "jpeg";  ///< jpeg or png
  int jpeg_quality = 90;       ///< [1, 100]
  int png_level = 3;           ///< [0, 9]
};

/// "" when usable, else why not.
std::string validate(const ImageCoding& c);

/// An 8-bit grey (1 channel) or BGR (3 channels) image, coded; `source_encoding` is the
/// message's (recorded in the format). Throws std::invalid_argument on another image type or
/// bad coding parameters.
EncodedImage encodeImage(const cv::Mat& image, const std::string& source_encoding, const ImageCoding& coding);

/// The decoded image: 8-bit grey (1 channel) or BGR (3 channels); empty with `why` when the
/// bytes are not an image OpenCV decodes.
cv::Mat decodeImage(const std::vector<std::uint8_t>& data, std::string* why);

}  // namespace vs_nav_perception
