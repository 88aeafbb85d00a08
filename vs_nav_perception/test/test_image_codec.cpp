// The compressed transport's coding: what is sent is what is received (PNG exactly, JPEG
// within its loss), in compressed_image_transport's format strings; garbage is refused.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vs_nav_perception/image_codec.h"

using namespace vs_nav_perception;

namespace {
const std::string kGraf = "/usr/share/doc/opencv-doc/examples/data/graf1.png";  // opencv-doc
}

TEST(ImageCodec, WhatIsSentIsWhatIsReceived) {
  const cv::Mat bgr = cv::imread(kGraf, cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  ImageCoding png;
  png.codec = "png";
  const EncodedImage p = encodeImage(grey, "mono8", png);
  EXPECT_EQ(p.format, "mono8; png compressed mono8");
  std::string why;
  const cv::Mat back = decodeImage(p.data, &why);
  ASSERT_EQ(back.channels(), 1) << why;
  EXPECT_EQ(cv::norm(back, grey, cv::NORM_INF), 0.0);
  const EncodedImage j = encodeImage(bgr, "bgr8", ImageCoding{});
  EXPECT_EQ(j.format, "bgr8; jpeg compressed bgr8");
  EXPECT_LT(j.data.size(), bgr.total() * 3 / 4);  // it compresses
  const cv::Mat jb = decodeImage(j.data, &why);
  ASSERT_EQ(jb.channels(), 3) << why;
  EXPECT_LT(cv::norm(jb, bgr, cv::NORM_L1) / bgr.total() / 3, 4.0);  // quality 90: a few grey levels
}

TEST(ImageCodec, BadInputsAreRefusedSayingWhy) {
  std::string why;
  EXPECT_TRUE(decodeImage({}, &why).empty());
  EXPECT_EQ(why, "no data");
  EXPECT_TRUE(decodeImage({1, 2, 3, 4, 5, 6, 7, 8}, &why).empty());
  EXPECT_NE(why.find("not a JPEG or PNG"), std::string::npos) << why;
  // a few bytes of header claiming a huge image: refused before OpenCV allocates for it
  // (the fuzz target found a JPEG's 30000 x 30000 let through by OpenCV's own 2^30 limit)
  cv::Mat small(8, 8, CV_8UC3, cv::Scalar(50, 100, 150));
  EncodedImage j = encodeImage(small, "bgr8", ImageCoding{});
  for (std::size_t i = 2; i + 9 < j.data.size(); ++i)
    if (j.data[i] == 0xFF && j.data[i + 1] == 0xC0) {  // SOF0: height, width
      j.data[i + 5] = j.data[i + 7] = 0x75;
      j.data[i + 6] = j.data[i + 8] = 0x30;  // 30000
      break;
    }
  EXPECT_TRUE(decodeImage(j.data, &why).empty());
  EXPECT_NE(why.find("declaring 30000 x 30000"), std::string::npos) << why;
  ImageCoding c;
  c.codec = "webp";
  EXPECT_NE(validate(c).find("jpeg or png"), std::string::npos);
  c = ImageCoding{};
  c.jpeg_quality = 0;
  EXPECT_NE(validate(c).find("jpeg_quality"), std::string::npos);
  EXPECT_THROW(encodeImage(cv::Mat(10, 10, CV_16UC1), "mono16", ImageCoding{}), std::invalid_argument);
}
