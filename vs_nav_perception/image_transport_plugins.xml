<!-- The "compressed" transport (compressed_image_transport's messages and names), which
     Debian does not package. Not to be installed beside ROS's compressed_image_transport:
     both would declare these names. -->
<library path="lib/libvs_nav_image_transport_plugins">
  <class name="image_transport/compressed_pub" type="vs_nav_perception::CompressedPublisher"
         base_class_type="image_transport::PublisherPlugin">
    <description>JPEG or PNG images on TOPIC/compressed (sensor_msgs/CompressedImage).</description>
  </class>
  <class name="image_transport/compressed_sub" type="vs_nav_perception::CompressedSubscriber"
         base_class_type="image_transport::SubscriberPlugin">
    <description>Decodes TOPIC/compressed (JPEG or PNG) to bgr8 or mono8 images.</description>
  </class>
</library>
