<launch>
  <!-- The simulator alone.
       roslaunch vs_nav_sim sim.launch world:=... gui:=true|false record:=true|false -->
  <arg name="world" default="$(find vs_nav_sim)/worlds/thesis_experiment.yaml"/>
  <arg name="gui" default="false"/>
  <arg name="record" default="false"/>
  <arg name="rate_factor" default="1.0"/>
  <arg name="scenario" default=""/>  <!-- a scenario file: its world and start replace world -->
  <arg name="stereo" default="true"/>  <!-- render and publish the stereo pair -->
  <arg name="config" default="$(find vs_nav_sim)/config/simulator.yaml"/>
  <!-- bag file written when record:=true (directory created if needed) -->
  <arg name="bag" default="$(find vs_nav_sim)/../results/sim/sim.bag"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="vs_nav_sim" type="simulator" name="simulator" required="true" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="world" value="$(arg world)"/>
    <param name="rate_factor" value="$(arg rate_factor)"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="stereo/enabled" value="$(arg stereo)"/>
  </node>

  <include if="$(arg record)" file="$(find vs_nav_sim)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="stereo" value="$(arg stereo)"/>
  </include>

  <node if="$(arg gui)" pkg="rviz" type="rviz" name="rviz" args="--opengl 210 -d $(find vs_nav_sim)/rviz/sim.rviz"/>
</launch>
