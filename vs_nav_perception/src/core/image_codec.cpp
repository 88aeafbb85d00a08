#include "vs_nav_perception/image_codec.h"

#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace vs_nav_perception {

std::string validate(const ImageCoding& c) {
  std::string e;
  if (c.codec != "jpeg" && c.codec != "png") e += "format must be jpeg or png (got '" + c.codec + "'); ";
  if (!(c.jpeg_quality >= 1 && c.jpeg_quality <= 100)) e += "jpeg_quality must be in [1, 100]; ";
  if (!(c.png_level >= 0 && c.png_level <= 9)) e += "png_level must be in [0, 9]; ";
  return e;
}

EncodedImage encodeImage(const cv::Mat& image, const std::string& source_encoding, const ImageCoding& coding) {
  const std::string bad = validate(coding);
  if (!bad.empty()) throw std::invalid_argument(bad);
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("only 8-bit grey or BGR images are coded");
  EncodedImage out;
  const std::string coded = image.channels() == 1 ? "mono8" : "bgr8";
  out.format = source_encoding + "; " + coding.codec + " compressed " + coded;
  const std::vector<int> params = coding.codec == "jpeg"
                                      ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, coding.jpeg_quality}
                                      : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, coding.png_level};
  if (!cv::imencode(coding.codec == "jpeg" ? ".jpg" : ".png", image, out.data, params))
    throw std::invalid_argument("OpenCV could not code the image as " + coding.codec);
  return out;
}

cv::Mat decodeImage(const std::vector<std::uint8_t>& data, std::string* why) {
  if (data.empty()) {
    *why = "no data";
    return {};
  }
  cv::Mat im;
  try {
    im = cv::imdecode(data, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    *why = std::string("not decodable: ") + e.what();
    return {};
  }
  if (im.empty()) {
    *why = "not a JPEG or PNG image OpenCV decodes";
    return {};
  }
  if (im.depth() != CV_8U) im.convertTo(im, CV_8U, im.depth() == CV_16U ? 1.0 / 256 : 1.0);
  if (im.channels() == 4) cv::cvtColor(im, im, cv::COLOR_BGRA2BGR);
  if (im.channels() != 1 && im.channels() != 3) {
    *why = "a " + std::to_string(im.channels()) + "-channel image (grey or colour expected)";
    return {};
  }
  return im;
}

}  // namespace vs_nav_perception
