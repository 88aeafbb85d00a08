// image_transport's "compressed" transport (JPEG / PNG in sensor_msgs/CompressedImage), for
// Debian, which does not package compressed_image_transport: the camera on the robot,
// vs_nav on another PC (the thesis's Lina, §3.5.6), or an IP camera's JPEG stream. The
// messages are compressed_image_transport's (format strings, <topic>/compressed), so either
// end may be the ROS plugin. Parameters: publisher <topic>/compressed/format (jpeg | png),
// jpeg_quality [1, 100] (90), png_level [0, 9] (3).
#include <cv_bridge/cv_bridge.h>
#include <image_transport/simple_publisher_plugin.h>
#include <image_transport/simple_subscriber_plugin.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/CompressedImage.h>

#include <sensor_msgs/image_encodings.h>

#include "vs_nav_perception/image_codec.h"

namespace vs_nav_perception {

class CompressedPublisher : public image_transport::SimplePublisherPlugin<sensor_msgs::CompressedImage> {
 public:
  std::string getTransportName() const override { return "compressed"; }

 protected:
  void publish(const sensor_msgs::Image& message, const PublishFn& publish_fn) const override {
    ImageCoding c;
    nh().getParamCached("format", c.codec);
    nh().getParamCached("jpeg_quality", c.jpeg_quality);
    nh().getParamCached("png_level", c.png_level);
    namespace enc = sensor_msgs::image_encodings;
    cv::Mat image;
    try {  // 8-bit grey stays grey, colour is coded as BGR (compressed_image_transport's rule)
      const bool grey = enc::numChannels(message.encoding) == 1;
      image = cv_bridge::toCvCopy(message, grey ? enc::MONO8 : enc::BGR8)->image;
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "compressed transport (%s): image not coded: %s", getTopic().c_str(), e.what());
      return;
    }
    try {
      const EncodedImage e = encodeImage(image, message.encoding, c);
      sensor_msgs::CompressedImage out;
      out.header = message.header;
      out.format = e.format;
      out.data = e.data;
      publish_fn(out);
    } catch (const std::invalid_argument& ex) {
      ROS_ERROR_THROTTLE(5.0, "compressed transport (%s): %s", getTopic().c_str(), ex.what());
    }
  }
};

class CompressedSubscriber : public image_transport::SimpleSubscriberPlugin<sensor_msgs::CompressedImage> {
 public:
  std::string getTransportName() const override { return "compressed"; }

 protected:
  void internalCallback(const sensor_msgs::CompressedImage::ConstPtr& message, const Callback& user_cb) override {
    std::string why;
    const cv::Mat image = decodeImage(message->data, &why);
    if (image.empty()) {
      ROS_ERROR_THROTTLE(5.0, "compressed transport (%s): image skipped: %s", getTopic().c_str(), why.c_str());
      return;
    }
    const std::string& e = image.channels() == 1 ? sensor_msgs::image_encodings::MONO8 : sensor_msgs::image_encodings::BGR8;
    user_cb(cv_bridge::CvImage(message->header, e, image).toImageMsg());
  }
};

}  // namespace vs_nav_perception

PLUGINLIB_EXPORT_CLASS(vs_nav_perception::CompressedPublisher, image_transport::PublisherPlugin)
PLUGINLIB_EXPORT_CLASS(vs_nav_perception::CompressedSubscriber, image_transport::SubscriberPlugin)
