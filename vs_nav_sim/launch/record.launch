<launch>
  <!-- Records what rviz shows into one bag. The camera goes in at 5 Hz under
       /camera/image_raw/throttled (30 Hz raw images would make ~1.6 GB a minute);
       docs/replay.md says how to play it back into rviz. -->
  <arg name="bag"/>
  <arg name="camera_rate" default="5.0"/>
  <!-- stereo:=true adds the stereo pair (15 Hz, ~9 MB/s before compression) and the VO's
       topics, for stereo_odometry_offline -->
  <arg name="stereo" default="false"/>
  <node pkg="topic_tools" type="throttle" name="camera_throttle"
        args="messages /camera/image_raw $(arg camera_rate) /camera/image_raw/throttled"/>
  <node pkg="topic_tools" type="throttle" name="overlay_throttle"
        args="messages /target/overlay $(arg camera_rate) /target/overlay/throttled"/>
  <arg name="stereo_topics" value="/stereo/left/image_raw /stereo/right/image_raw /stereo/left/camera_info
        /stereo/right/camera_info /vo/odom /vo/info /laser_odom" if="$(arg stereo)"/>
  <arg name="stereo_topics" value="" unless="$(arg stereo)"/>
  <node pkg="vs_nav_sim" type="record_bag.sh" name="record" output="screen"
        args="$(arg bag) $(arg stereo_topics) /tf /tf_static /scan /odom /ground_truth/odom /ground_truth/path
              /camera/image_raw/throttled /camera/camera_info /simulator/markers /simulator/collision
              /simulator/stats /cmd_vel /target/overlay/throttled /target /detection /obstacles
              /obstacles/markers /navigator/state /navigator/markers"/>
</launch>
