<launch>
  <!-- LandmarkDetector + TargetTracker in a nodelet manager (its own, or manager:=...). -->
  <arg name="manager" default="vs_nav_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="goal" default="[5.0, 0.0, 0.0]"/>   <!-- reference pose [x, y, yaw] in map -->
  <arg name="poster_size" default="[]"/>         <!-- [w, h] m, the goal's poster; [] = not given (measured) -->
  <arg name="odom_topic" default="odom"/>
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="landmark_detector"
        args="load vs_nav_perception/LandmarkDetector $(arg manager)" output="screen">
    <rosparam command="load" file="$(find vs_nav_perception)/config/landmark_detector.yaml"/>
    <rosparam param="reference_pose" subst_value="true">$(arg goal)</rosparam>
    <rosparam param="poster_size" subst_value="true">$(arg poster_size)</rosparam>
  </node>
  <node pkg="nodelet" type="nodelet" name="target_tracker"
        args="load vs_nav_perception/TargetTracker $(arg manager)" output="screen">
    <rosparam command="load" file="$(find vs_nav_perception)/config/target_tracker.yaml"/>
    <param name="odom_topic" value="$(arg odom_topic)"/>
  </node>
</launch>
