<launch>
  <!-- LaserObstacles in a nodelet manager (its own, or an existing one: manager:=...) -->
  <arg name="manager" default="vs_nav_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="knot_spacing" default="0.1"/>  <!-- m; the navigator wants 0.3 (smoother curvature) -->
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="laser_obstacles" args="load vs_nav_obstacles/LaserObstacles $(arg manager)"
        output="screen">
    <rosparam command="load" file="$(find vs_nav_obstacles)/config/laser_obstacles.yaml"/>
    <param name="knot_spacing" value="$(arg knot_spacing)"/>
  </node>
</launch>
