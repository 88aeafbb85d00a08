<launch>
  <!-- LaserOdometry in a nodelet manager (its own, or an existing one: manager:=...):
       /scan + /odom -> /laser_odom, the stereo odometry's heading source (its ~heading_odom_topic) -->
  <arg name="manager" default="vs_nav_manager"/>
  <arg name="start_manager" default="true"/>
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="laser_odometry" args="load vs_nav_obstacles/LaserOdometry $(arg manager)"
        output="screen">
    <rosparam command="load" file="$(find vs_nav_obstacles)/config/laser_odometry.yaml"/>
  </node>
</launch>
