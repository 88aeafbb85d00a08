<launch>
  <!-- The Navigator in a nodelet manager (its own, or manager:=...). -->
  <arg name="manager" default="vs_nav_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="law" default="IJP"/>
  <arg name="positioning" default="axis"/>
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <!-- respawn: a loader that dies takes its nodelet out of the manager (its bond), and the
       respawned one loads it again; the goal being driven ends ABORTED "the navigator was
       unloaded" with a zero command, a new goal is driven (test_navigator_respawn.py) -->
  <node pkg="nodelet" type="nodelet" name="navigator" args="load vs_nav_control/Navigator $(arg manager)" output="screen"
        respawn="true" respawn_delay="2">
    <rosparam command="load" file="$(find vs_nav_control)/config/navigator.yaml"/>
    <param name="odom_topic" value="$(arg odom_topic)"/>
    <param name="servo/law" value="$(arg law)"/>
    <param name="positioning/scheme" value="$(arg positioning)"/>
  </node>
</launch>
