// libFuzzer target: the images vs_nav reads from outside. The first byte picks the path:
// even, the bytes are a compressed image (decodeImage: the "compressed" transport, and
// cv::imdecode as a reference file is read); odd, a sensor_msgs/Image whose width, height,
// step and encoding come from the next 9 bytes and its data from the rest (toMat). Either
// returns an image of the size it says, or refuses; never a crash, an out-of-bounds read or
// undefined behaviour (address + undefined sanitizers).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "../../src/ros/image_message.h"
#include "vs_nav_perception/image_codec.h"

namespace {
const char* const kEncodings[] = {"mono8", "bgr8", "rgb8", "16UC1", "", "yuv422", "bgra8", "mono16"};

std::uint32_t word(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  if (data[0] % 2 == 0) {
    const std::vector<std::uint8_t> bytes(data + 1, data + size);
    std::string why;
    const cv::Mat m = vs_nav_perception::decodeImage(bytes, &why);
    if (!m.empty() && (m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3))) std::abort();
    if (m.empty() && why.empty()) std::abort();  // a refusal says why
    return 0;
  }
  if (size < 10) return 0;
  sensor_msgs::Image img;
  // small sides mostly (the top bits of a word would make every image a refusal)
  img.width = word(data + 1) % 4 == 0 ? word(data + 1) : word(data + 1) % 64;
  img.height = word(data + 5) % 4 == 0 ? word(data + 5) : word(data + 5) % 64;
  img.encoding = kEncodings[data[9] % 8];
  const std::size_t channels = img.encoding == "mono8" ? 1 : 3;
  img.step = data[9] & 0x80 ? static_cast<std::uint32_t>(img.width * channels + (data[9] & 0x7) - 3) : img.width * channels;
  img.data.assign(data + 10, data + size);
  std::string why;
  const cv::Mat m = vs_nav_perception::toMat(img, &why);
  if (m.empty()) {
    if (why.empty()) std::abort();
    return 0;
  }
  if (m.cols != static_cast<int>(img.width) || m.rows != static_cast<int>(img.height)) std::abort();
  volatile unsigned sum = 0;  // every pixel read: the sanitizer sees a copy beyond the data
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols * m.channels(); ++c) sum += m.ptr<std::uint8_t>(r)[c];
  return 0;
}
