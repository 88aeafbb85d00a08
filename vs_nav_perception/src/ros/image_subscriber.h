// The camera image subscription the detector and the tracker share: image_transport with
// ~image_transport (raw or compressed). Wiring only.
#pragma once

#include <string>

#include <image_transport/image_transport.h>
#include <ros/ros.h>

namespace vs_nav_perception {

/// Subscribes `base` (resolved here, so that a remapping of it holds for TOPIC/compressed
/// too: image_transport 1.12 does not apply it). An empty subscriber and `problem` set when
/// the transport named in ~image_transport cannot be loaded.
template <class T>
image_transport::Subscriber subscribeImage(image_transport::ImageTransport& it, ros::NodeHandle& nh,
                                           ros::NodeHandle& pnh, const std::string& base, std::uint32_t queue,
                                           void (T::*callback)(const sensor_msgs::ImageConstPtr&), T* object,
                                           std::string* problem) {
  try {
    return it.subscribe(nh.resolveName(base), queue, callback, object,
                        image_transport::TransportHints("raw", ros::TransportHints(), pnh));
  } catch (const image_transport::TransportLoadException& e) {
    *problem = std::string("~image_transport: ") + e.what() + " (raw or compressed)";
    return {};
  }
}

}  // namespace vs_nav_perception
