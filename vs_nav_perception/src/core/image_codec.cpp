#include "vs_nav_perception/image_codec.h"

#include <algorithm>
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

namespace {

// A camera's frame is not larger than this: a header claiming more (a few bytes can claim
// 30000 x 30000, which OpenCV's own limit of 2^30 pixels lets through) is refused before
// anything is allocated for it.
constexpr long long kMaxPixels = 8192LL * 8192LL;

long long be16(const std::vector<std::uint8_t>& d, std::size_t i) { return (d[i] << 8) | d[i + 1]; }
long long be32(const std::vector<std::uint8_t>& d, std::size_t i) { return (be16(d, i) << 16) | be16(d, i + 2); }

/// The width and height a JPEG or PNG header declares; false (with `why`) for any other
/// format (the compressed transport's are JPEG and PNG) or a header too short to say.
bool declaredSize(const std::vector<std::uint8_t>& d, long long* w, long long* h, std::string* why) {
  static const std::uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (d.size() >= 24 && std::equal(kPng, kPng + 8, d.begin())) {  // IHDR first: width, height at 16
    *w = be32(d, 16);
    *h = be32(d, 20);
    return true;
  }
  if (d.size() >= 4 && d[0] == 0xFF && d[1] == 0xD8) {  // JPEG: the first SOF marker's
    std::size_t i = 2;
    while (i + 4 <= d.size()) {
      if (d[i] != 0xFF) break;
      const int marker = d[i + 1];
      if (marker == 0xFF) {  // fill byte
        ++i;
        continue;
      }
      if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
        i += 2;
        continue;
      }
      const std::size_t len = static_cast<std::size_t>(be16(d, i + 2));
      const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (sof) {
        if (i + 9 > d.size()) break;
        *h = be16(d, i + 5);
        *w = be16(d, i + 7);
        return true;
      }
      if (len < 2) break;
      i += 2 + len;
    }
    *why = "a JPEG without a frame header";
    return false;
  }
  *why = "not a JPEG or PNG image";
  return false;
}

}  // namespace

cv::Mat decodeImage(const std::vector<std::uint8_t>& data, std::string* why) {
  if (data.empty()) {
    *why = "no data";
    return {};
  }
  long long w = 0, h = 0;
  if (!declaredSize(data, &w, &h, why)) return {};
  if (w <= 0 || h <= 0 || w > kMaxPixels || h > kMaxPixels || w * h > kMaxPixels) {  // (no product overflow)
    *why = "a header declaring " + std::to_string(w) + " x " + std::to_string(h) + " pixels (at most " +
           std::to_string(kMaxPixels) + ")";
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
