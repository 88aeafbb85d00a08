<launch>
  <!-- StereoOdometry in a nodelet manager (its own, or manager:=...): stereo/{left,right}/image_raw
       + camera_info -> vo/odom, vo/info. -->
  <arg name="manager" default="vs_nav_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="publish_tf" default="false"/>
  <!-- a heading source's odometry (laser_odom: vs_nav_obstacles' LaserOdometry, its scan-matched
       heading); "" = the VO's own heading. Set here, after the yaml: it replaces the yaml's value -->
  <arg name="heading_odom_topic" default=""/>
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="stereo_odometry"
        args="load vs_nav_perception/StereoOdometry $(arg manager)" output="screen">
    <rosparam command="load" file="$(find vs_nav_perception)/config/stereo_odometry.yaml"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="heading_odom_topic" value="$(arg heading_odom_topic)"/>
  </node>
</launch>
